#!/usr/bin/python3
"""Runs a command that prints progress rows (`rbcshape run ... --verbose`: one line per history
row, "iter N ..."), sends it SIGINT as soon as a row reports iteration >= N, and exits with the
command's exit code. The signal lands at a known point of the run, however fast or loaded the
machine is: no sleep decides it.

Usage: interrupt_after.py N COMMAND [ARGS...]
"""
import re
import signal
import subprocess
import sys

after = int(sys.argv[1])
proc = subprocess.Popen(sys.argv[2:], stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
sent = False
for line in proc.stderr:
    m = re.match(r"\s*iter\s+(\d+)", line)
    if not sent and m and int(m.group(1)) >= after:
        proc.send_signal(signal.SIGINT)
        sent = True
rc = proc.wait()
if not sent:
    sys.exit(f"interrupt_after: the run ended (exit {rc}) before iteration {after}")
sys.exit(rc)
