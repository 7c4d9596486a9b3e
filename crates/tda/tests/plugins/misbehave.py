"""A plugin that misbehaves in the way its first argument names, for the external family's
tests: each mode is one way a real plugin goes wrong.

  crash-at-hello   exits with status 3 before the handshake, saying why on stderr
  crash-at-solve   completes the handshake, then exits with status 4 on the first batch
  hang             completes the handshake, then sleeps instead of answering
  garbage          answers the first batch with bytes that are not a frame
  short            answers for one pose fewer than the batch had
  bad-status       answers with a status code the protocol does not have
  lie              claims `solved` with tensions that miss W f = w (a wrong answer)
  old-version      accepts protocol version 0 at the handshake
  error            sends an error frame instead of an answer
  prints           prints to stdout while serving through the helper (redirected: works)
"""

import os
import struct
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                "../../../../plugins/python"))
import cablebench_plugin as cp  # noqa: E402
import p2_stdlib  # noqa: E402

mode = sys.argv[1]
stdin, stdout = sys.stdin.buffer, sys.stdout.buffer

if mode == "crash-at-hello":
    sys.stderr.write("misbehave: cannot load my model file\n")
    sys.exit(3)

if mode in ("lie", "prints"):
    def solve(W, w, f_min, f_max, f_mid):
        if mode == "prints":
            print("a stray print on stdout")
            return p2_stdlib.solve(W, w, f_min, f_max, f_mid)
        f, status, its = p2_stdlib.solve(W, w, f_min, f_max, f_mid)
        return [v + 1.0 for v in f], cp.SOLVED, its
    cp.serve(solve)
    sys.exit(0)

kind, payload = cp.read_frame(stdin)
version = 0 if mode == "old-version" else cp.PROTOCOL_VERSION
cp.write_frame(stdout, cp.READY, struct.pack("<I", version) + b"misbehave " + mode.encode())
frame = cp.read_frame(stdin)
if frame is None:
    sys.exit(0)
kind, payload = frame
m, n = struct.unpack_from("<II", payload, 0)
if mode == "crash-at-solve":
    sys.stderr.write("misbehave: segmentation fault (pretend)\n")
    sys.stderr.flush()
    os._exit(4)
elif mode == "hang":
    time.sleep(3600)
elif mode == "garbage":
    stdout.write(b"Traceback (most recent call last): oops\n" * 4)
    stdout.flush()
    time.sleep(5)
elif mode == "error":
    cp.write_frame(stdout, cp.ERROR, b"misbehave: the licence server is unreachable")
    time.sleep(5)
else:
    poses = m - 1 if mode == "short" else m
    code = 42 if mode == "bad-status" else 0
    answer = (struct.pack("<II", poses, n) + b"\0" * (8 * poses * n) + b"\0" * (8 * poses)
              + b"\0" * (4 * poses) + bytes([code]) * poses)
    cp.write_frame(stdout, cp.ANSWER, answer)
    time.sleep(5)
