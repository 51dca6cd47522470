"""``python -m tvsim``: the command line (normally started through ``./tvsim``)."""

from tvsim.cli import main

if __name__ == "__main__":
    main()
