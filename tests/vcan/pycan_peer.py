#!/usr/bin/python3
"""An independent SocketCAN peer for the vcan suite, built on python3-can's socketcan interface.

  pycan_peer.py IFACE N_ECHO N_TIMED

Prints "ready"; receives N_ECHO frames and answers each with id+1 and the same data/flags; prints one
line per received frame ("ID EXT RTR DLC HEX"); waits for a line on stdin; sends N_TIMED frames 0x3A0
whose 8 data bytes are time.time_ns() (little endian) read just before each send; exits 0.
One process for both directions because python starts slowly in an emulated guest.
"""
import sys
import time

import can


def main() -> int:
    iface, n_echo, n_timed = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    bus = can.interface.Bus(channel=iface, interface="socketcan")
    try:
        print("ready", flush=True)
        seen = []
        while len(seen) < n_echo:
            msg = bus.recv(timeout=60.0)
            if msg is None:
                print("timeout", flush=True)
                return 3
            seen.append(msg)
            bus.send(can.Message(arbitration_id=msg.arbitration_id + 1, is_extended_id=msg.is_extended_id,
                                 is_remote_frame=msg.is_remote_frame, dlc=msg.dlc, data=msg.data))
        for msg in seen:
            print(f"{msg.arbitration_id:X} {int(msg.is_extended_id)} {int(msg.is_remote_frame)} {msg.dlc} "
                  f"{bytes(msg.data).hex().upper()}", flush=True)
        sys.stdin.readline()
        for _ in range(n_timed):
            stamp = time.time_ns()
            bus.send(can.Message(arbitration_id=0x3A0, is_extended_id=False, data=stamp.to_bytes(8, "little")))
            time.sleep(0.002)
        return 0
    finally:
        bus.shutdown()


if __name__ == "__main__":
    sys.exit(main())
