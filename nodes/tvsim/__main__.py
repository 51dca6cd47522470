"""``python -m tvsim``: the command line (normally started through ``./tvsim``).

``kill -USR2 PID`` makes any tvsim process print every thread's Python stack to stderr (a hang's
diagnosis without a debugger); the process goes on.
"""

import faulthandler
import signal

from tvsim.cli import main

if __name__ == "__main__":
    faulthandler.register(signal.SIGUSR2, all_threads=True)
    main()
