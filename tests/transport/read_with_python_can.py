#!/usr/bin/python3
"""Reads a candump -L log with python-can's CanutilsLogReader (independent of our C++ reader) and prints
one normalised line per message: "SEC.USEC ID std|ext data|rtr DLC HEX" or "SEC.USEC error"."""
import sys

from can.io.canutils import CanutilsLogReader

for msg in CanutilsLogReader(sys.argv[1]):
    stamp = f"{msg.timestamp:.6f}"
    if msg.is_error_frame:
        print(f"{stamp} error")
        continue
    kind = "ext" if msg.is_extended_id else "std"
    rtr = "rtr" if msg.is_remote_frame else "data"
    print(f"{stamp} {msg.arbitration_id:X} {kind} {rtr} {msg.dlc} {bytes(msg.data).hex().upper()}")
