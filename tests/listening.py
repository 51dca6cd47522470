"""What a process tree listens on: every inet socket bound to an address (TCP listening or UDP), read with psutil."""

from __future__ import annotations

import ipaddress
import socket
from dataclasses import dataclass

import psutil


@dataclass(frozen=True)
class Bound:
    """One bound socket of a process."""

    process: str
    proto: str
    ip: str
    port: int


def _name(p: psutil.Process) -> str:
    try:
        return f"{p.pid} {p.name()} {' '.join(p.cmdline()[1:5])}"
    except (psutil.NoSuchProcess, psutil.ZombieProcess):
        return str(p.pid)


def bound_sockets(pid: int) -> set[Bound]:
    """The bound sockets of ``pid`` and all its descendants (TCP: listening only; UDP: all, any UDP socket receives)."""
    try:
        top = psutil.Process(pid)
        procs = [top, *top.children(recursive=True)]
    except psutil.NoSuchProcess:
        return set()
    out: set[Bound] = set()
    for p in procs:
        try:
            conns = p.net_connections(kind="inet")
        except (psutil.NoSuchProcess, psutil.ZombieProcess, psutil.AccessDenied):
            continue
        for c in conns:
            if not c.laddr:
                continue
            if c.type == socket.SOCK_STREAM and c.status != psutil.CONN_LISTEN:
                continue
            out.add(Bound(_name(p), "tcp" if c.type == socket.SOCK_STREAM else "udp", c.laddr.ip, c.laddr.port))
    return out


def beyond(socks: set[Bound], allowed: list[str]) -> list[Bound]:
    """The sockets bound to an address outside ``allowed`` (an address, or a network such as 127.0.0.0/8)."""
    nets = [ipaddress.ip_network(a, strict=False) for a in allowed]
    return sorted((s for s in socks if not any(ipaddress.ip_address(s.ip) in n for n in nets)), key=lambda s: (s.ip, s.port))


def host_address() -> str | None:
    """An IPv4 address of this host that is not loopback (None: there is none)."""
    for addrs in psutil.net_if_addrs().values():
        for a in addrs:
            if a.family == socket.AF_INET and not ipaddress.ip_address(a.address).is_loopback:
                return a.address
    return None
