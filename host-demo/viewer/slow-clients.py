#!/usr/bin/env python3
"""Slow clients against a running `waveslice view`, then ordinary requests: their latency and
the server's thread count.

    waveslice view tests/fixtures/tiny.wsb --port 8123 --out /tmp/v & pid=$!
    ulimit -n 8192; python3 host-demo/viewer/slow-clients.py 8123 --pid $pid --clients 2000

Each slow client sends the start of a request head ("GET / HTTP/1.1\\r\\n") and then one byte a
second, never the blank line that ends the head. With --reconnect, a client the server has
closed connects again at once (the slots stay contested). The ordinary request is `GET PATH`
with the right Host, timed from connect to its last byte.
"""

import argparse
import os
import socket
import sys
import time


def threads(pid):
    return len(os.listdir(f"/proc/{pid}/task")) if pid else None


def cpu_seconds(pid):
    if not pid:
        return None
    fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def slow_client(port):
    s = socket.create_connection(("127.0.0.1", port), timeout=10)
    s.sendall(b"GET / HTTP/1.1\r\n")
    s.setblocking(False)
    return s


def dribble(clients, port, reconnect):
    """One byte to each client; returns how many were still open (before reconnecting)."""
    open_before = 0
    for i, s in enumerate(clients):
        alive = s is not None
        if alive:
            try:
                s.send(b"a")
                # A closed connection shows as end of file (or a reset) on reading.
                if s.recv(4096) == b"":
                    alive = False
            except BlockingIOError:
                pass
            except OSError:
                alive = False
        if alive:
            open_before += 1
        else:
            if s is not None:
                s.close()
            clients[i] = slow_client(port) if reconnect else None
    return open_before


def ordinary(port, path):
    started = time.perf_counter()
    s = socket.create_connection(("127.0.0.1", port), timeout=30)
    s.sendall(f"GET {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n\r\n".encode())
    data = b""
    while chunk := s.recv(65536):
        data += chunk
    s.close()
    return (time.perf_counter() - started) * 1000, data.split(b" ", 2)[1].decode() if data else "none"


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("port", type=int)
    p.add_argument("--pid", type=int, help="the server's process id: its threads and CPU time")
    p.add_argument("--clients", type=int, default=2000)
    p.add_argument("--seconds", type=float, default=3.0, help="how long to dribble before measuring")
    p.add_argument("--requests", type=int, default=5, help="ordinary requests, one a dribble round")
    p.add_argument("--path", default="/tiny.wsb")
    p.add_argument("--reconnect", action="store_true")
    a = p.parse_args()

    quiet = ordinary(a.port, a.path)
    print(f"before: ordinary request {quiet[0]:.2f} ms ({quiet[1]}), server threads {threads(a.pid)}")
    t0 = time.perf_counter()
    clients = [slow_client(a.port) for _ in range(a.clients)]
    most = threads(a.pid)
    print(f"{a.clients} slow clients connected in {(time.perf_counter() - t0) * 1000:.0f} ms; server threads {most}")
    cpu0, t1 = cpu_seconds(a.pid), time.perf_counter()
    while time.perf_counter() - t1 < a.seconds:
        dribble(clients, a.port, a.reconnect)
        time.sleep(1.0)
    worst = 0.0
    for i in range(a.requests):
        still = dribble(clients, a.port, a.reconnect)
        ms, status = ordinary(a.port, a.path)
        worst = max(worst, ms)
        most = max(most or 0, threads(a.pid) or 0)
        print(f"request {i + 1}: {ms:.2f} ms ({status}); slow clients the server still held: {still}; "
              f"server threads {threads(a.pid)}")
        time.sleep(1.0)
    if a.pid:
        busy = (cpu_seconds(a.pid) - cpu0) / (time.perf_counter() - t1)
        print(f"server CPU while it lasted: {busy * 100:.1f} % of a core")
    print(f"worst ordinary request: {worst:.2f} ms; most server threads seen: {most}")
    for s in clients:
        if s is not None:
            s.close()


if __name__ == "__main__":
    sys.exit(main())
