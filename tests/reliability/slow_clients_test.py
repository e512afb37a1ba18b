#!/usr/bin/env python3
"""Slow clients must not starve the HTTP pool: while 20 connections sit idle, 20 send
half a request line and stall, 10 trickle a header byte every 0.5 s (slowloris) and 10
send their headers and then trickle the body,
GET /v1/health still answers quickly; the server drops the stalled and trickling
connections after their deadlines (idle: the keep-alive timeout; headers: the read
timeout for line and headers together; a body trickling in at 2 bytes/s: the request
timeout), and a SIGTERM does not wait for clients that
are still sending headers.

usage: slow_clients_test.py BUILD/lookout
"""
import socket
import statistics
import sys
import threading
import time

from service import Service, temp_db

IDLE, STALLED, TRICKLING, SLOW_BODIES = 20, 20, 10, 10
READ_TIMEOUT_S, KEEP_ALIVE_S, REQUEST_TIMEOUT_S = 3, 2, 4
HEALTH_REQUESTS = 20
HEALTH_MAX_S = 0.5  # each health request, while the slow clients hold their connections


def open_connection(port):
    s = socket.create_connection(("127.0.0.1", port), timeout=30)
    s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    return s


def closed_by_server(s, until):
    """Waits until the time `until` for the server to close (EOF, a reset, or an answer
    and then EOF); returns when that happened (time.time()), or None."""
    try:
        while True:
            s.settimeout(max(until - time.time(), 0.01))
            chunk = s.recv(65536)
            if not chunk:
                return time.time()
    except (ConnectionResetError, BrokenPipeError):
        return time.time()
    except socket.timeout:
        return None


def main(binary):
    service = Service(binary, temp_db(), "--read-timeout", str(READ_TIMEOUT_S),
                      "--keep-alive-timeout", str(KEEP_ALIVE_S), "--request-timeout", str(REQUEST_TIMEOUT_S)).start()
    t_open = time.time()
    idle = [open_connection(service.port) for _ in range(IDLE)]
    stalled = [open_connection(service.port) for _ in range(STALLED)]
    for s in stalled:
        s.sendall(b"GET /v1/hea")
    trickling = [open_connection(service.port) for _ in range(TRICKLING)]
    # Whole headers at once, then a body of 1000 bytes at 2 bytes a second.
    slow_bodies = [open_connection(service.port) for _ in range(SLOW_BODIES)]
    for s in slow_bodies:
        s.sendall(b"POST /v1/forests HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                  b"Content-Length: 1000\r\n\r\n")
    stop = threading.Event()
    trickle_sent = {id(s): 0 for s in trickling + slow_bodies}

    def trickle():
        header = b"GET /v1/health HTTP/1.1\r\nHost: x\r\nX-Slow: " + b"a" * 1000
        i = 0
        while not stop.is_set() and i < len(header):
            for s in trickling + slow_bodies:
                try:
                    s.sendall(header[i:i + 1] if s in trickling else b" ")
                    trickle_sent[id(s)] += 1
                except OSError:
                    pass
            i += 1
            stop.wait(0.5)

    trickler = threading.Thread(target=trickle)
    trickler.start()
    time.sleep(0.3)  # every slow connection has been accepted and handed to a thread

    latencies = []
    for _ in range(HEALTH_REQUESTS):
        t0 = time.time()
        status, _, _ = service.request("GET", "/v1/health", timeout=30)
        latencies.append(time.time() - t0)
        if status != 200:
            latencies[-1] = float("inf")

    # The server, not the client, ends every slow connection.
    until = t_open + max(READ_TIMEOUT_S, REQUEST_TIMEOUT_S) + 2
    idle_closed = [closed_by_server(s, until) for s in idle]
    stalled_closed = [closed_by_server(s, until) for s in stalled]
    trickle_closed = [closed_by_server(s, until) for s in trickling]
    body_closed = [closed_by_server(s, until) for s in slow_bodies]
    stop.set()
    trickler.join()
    for s in idle + stalled + trickling + slow_bodies:
        s.close()
    alive = service.alive()
    # SIGTERM while fresh clients are half-way through their headers: the server must not
    # wait out their header deadlines before it exits.
    late = [open_connection(service.port) for _ in range(STALLED)]
    for s in late:
        s.sendall(b"POST /v1/forests HTTP/1.1\r\nHost: x\r\nContent-")
    time.sleep(0.3)
    t_term = time.time()
    service.terminate()
    exit_code = service.proc.wait(timeout=30)
    exit_s = time.time() - t_term
    for s in late:
        s.close()

    def closed_after(results):
        done = [t for t in results if t is not None]
        return f"{len(done)}/{len(results)} closed by the server" + \
            (f" ({min(done) - t_open:.1f} to {max(done) - t_open:.1f} s after opening)" if done else "")

    print(f"{IDLE} idle + {STALLED} stalled + {TRICKLING} trickling-header + {SLOW_BODIES} trickling-body "
          f"connections, default HTTP pool, read timeout {READ_TIMEOUT_S} s, request timeout {REQUEST_TIMEOUT_S} s, "
          f"keep-alive {KEEP_ALIVE_S} s")
    print(f"GET /v1/health x{HEALTH_REQUESTS} meanwhile: median {1000 * statistics.median(latencies):.1f} ms, "
          f"max {1000 * max(latencies):.1f} ms (limit {1000 * HEALTH_MAX_S:.0f} ms)")
    print(f"idle: {closed_after(idle_closed)}; stalled: {closed_after(stalled_closed)}; "
          f"trickling headers: {closed_after(trickle_closed)} after at most "
          f"{max(trickle_sent[id(s)] for s in trickling)} bytes; trickling bodies: {closed_after(body_closed)} after at "
          f"most {max(trickle_sent[id(s)] for s in slow_bodies)} body bytes")
    print(f"SIGTERM with {STALLED} clients mid-headers: exit code {exit_code} after {exit_s:.2f} s "
          f"(their header deadline: {READ_TIMEOUT_S} s)")
    ok = (max(latencies) <= HEALTH_MAX_S and all(t is not None for t in idle_closed + stalled_closed + trickle_closed + body_closed)
          and alive and exit_code == 0 and exit_s < READ_TIMEOUT_S - 1)
    print("slow clients:", "1 passed, 0 failed" if ok else "0 passed, 1 failed")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
