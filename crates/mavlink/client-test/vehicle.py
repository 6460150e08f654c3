"""Starts `quatcopter mavlink` for a client test and stops it."""

import socket
import subprocess
import sys
import time


def free_udp_port():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Vehicle:
    """`quatcopter mavlink ARGS...` as a child process."""

    def __init__(self, binary, *args, command="mavlink"):
        self.args = [binary, command, *map(str, args)]
        self.banner = []
        self.proc = subprocess.Popen(
            self.args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
        )
        # The banner ends with "Ctrl-C to stop." once the sockets are bound.
        deadline = time.time() + 30
        lines = []
        while time.time() < deadline:
            line = self.proc.stdout.readline()
            if not line:
                break
            lines.append(line)
            self.banner.append(line)
            if "Ctrl-C" in line:
                return
        self.stop()
        sys.exit("the vehicle did not start:\n" + "".join(lines))

    def alive(self):
        return self.proc.poll() is None

    def stop(self):
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()


def check(cond, what):
    if not cond:
        raise AssertionError(what)
    print("ok:", what)


def until(what, timeout, fn, every=0.02):
    """Calls fn() until it returns something truthy; fails after timeout s."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        v = fn()
        if v:
            return v
        time.sleep(every)
    raise AssertionError(f"timed out ({timeout} s): {what}")
