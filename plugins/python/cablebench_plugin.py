"""Turn one Python function into a cablebench external method (protocol version 1,
``plugins/PROTOCOL.md``).

Per pose, with plain Python lists (no NumPy needed)::

    from cablebench_plugin import serve

    def solve(W, w, f_min, f_max, f_mid):
        ...                        # W: 6 lists of n floats; the others: lists
        return tensions            # n floats, or (tensions, status, iterations)

    serve(solve)

A whole batch at once, with NumPy arrays (``W`` is (m, 6, n), ``w`` (m, 6), the limits
and ``f_mid`` (m, n), ``ids`` (m,))::

    def solve_batch(W, w, f_min, f_max, f_mid, ids):
        return tensions            # (m, n), or (tensions, status, iterations), each (m,)

    serve(solve_batch, batch=True)

Statuses are the protocol's codes: ``SOLVED`` (0), ``ALMOST_SOLVED`` (1), ``INFEASIBLE``
(2), ``MAX_ITERATIONS`` (3), ``NUMERICAL_ERROR`` (4), ``RANK_DEFICIENT`` (5). An exception
raised for one pose makes that pose ``NUMERICAL_ERROR``; one raised for a batch is sent to
cablebench as the plugin's error message. The method's own time is measured here, around
each call (a batch's time divided evenly over its poses). While serving, ``print`` writes to
stderr: stdout carries the protocol.
"""

import array
import struct
import sys
import time
import traceback

PROTOCOL_VERSION = 1
MAGIC = b"CBXP"
HELLO, READY, SOLVE, ANSWER, ERROR = 1, 2, 3, 4, 5
SOLVED, ALMOST_SOLVED, INFEASIBLE, MAX_ITERATIONS, NUMERICAL_ERROR, RANK_DEFICIENT = range(6)

_HEADER = struct.Struct("<4sIQ")


def _read_exact(stream, size):
    data = stream.read(size)
    if data is None or len(data) != size:
        return None
    return data


def read_frame(stream):
    """The next frame as (kind, payload), or None at the end of the stream."""
    header = _read_exact(stream, _HEADER.size)
    if header is None:
        return None
    magic, kind, length = _HEADER.unpack(header)
    if magic != MAGIC:
        raise ValueError("a frame did not start with CBXP")
    payload = _read_exact(stream, length) if length else b""
    if payload is None:
        return None
    return kind, payload


def write_frame(stream, kind, payload):
    """Writes one frame and flushes it."""
    stream.write(_HEADER.pack(MAGIC, kind, len(payload)))
    stream.write(payload)
    stream.flush()


def _doubles(payload, offset, count):
    values = array.array("d")
    values.frombytes(payload[offset:offset + 8 * count])
    if sys.byteorder != "little":
        values.byteswap()
    return values


def _answer(tensions, own_ns, iterations, status, m, n):
    values = array.array("d", tensions)
    times = array.array("Q", own_ns)
    counts = array.array("I", iterations)
    if sys.byteorder != "little":
        for a in (values, times, counts):
            a.byteswap()
    return (struct.pack("<II", m, n) + values.tobytes() + times.tobytes()
            + counts.tobytes() + bytes(status))


def _split(result):
    """(tensions, status, iterations) from what a user function returned."""
    if isinstance(result, tuple) and len(result) == 3:
        return result
    return result, SOLVED, 0


def _solve_per_pose(solve, payload):
    m, n = struct.unpack_from("<II", payload, 0)
    offset = 8 + 8 * m
    W = _doubles(payload, offset, m * 6 * n)
    offset += 8 * m * 6 * n
    w = _doubles(payload, offset, m * 6)
    offset += 8 * m * 6
    f_min = _doubles(payload, offset, m * n)
    f_max = _doubles(payload, offset + 8 * m * n, m * n)
    f_mid = _doubles(payload, offset + 16 * m * n, m * n)
    tensions, own_ns, iterations, status = [], [], [], []
    for k in range(m):
        rows = [list(W[(k * 6 + r) * n:(k * 6 + r + 1) * n]) for r in range(6)]
        pick = lambda a, size: list(a[k * size:(k + 1) * size])
        start = time.perf_counter_ns()
        try:
            f, code, its = _split(solve(rows, pick(w, 6), pick(f_min, n), pick(f_max, n),
                                        pick(f_mid, n)))
            f = [float(v) for v in f]
            if len(f) != n:
                raise ValueError(f"{len(f)} tensions for {n} cables")
        except Exception:  # one pose's failure is that pose's status
            f, code, its = [float("nan")] * n, NUMERICAL_ERROR, 0
        own_ns.append(time.perf_counter_ns() - start)
        tensions.extend(f)
        status.append(int(code))
        iterations.append(int(its))
    return _answer(tensions, own_ns, iterations, status, m, n)


def _solve_batch(solve, payload):
    import numpy as np

    m, n = struct.unpack_from("<II", payload, 0)
    ids = np.frombuffer(payload, "<u8", m, 8)
    offset = 8 + 8 * m
    W = np.frombuffer(payload, "<f8", m * 6 * n, offset).reshape(m, 6, n)
    offset += 8 * m * 6 * n
    w = np.frombuffer(payload, "<f8", m * 6, offset).reshape(m, 6)
    offset += 8 * m * 6
    f_min, f_max, f_mid = (np.frombuffer(payload, "<f8", m * n, offset + 8 * m * n * j)
                           .reshape(m, n) for j in range(3))
    start = time.perf_counter_ns()
    f, code, its = _split(solve(W, w, f_min, f_max, f_mid, ids))
    each = (time.perf_counter_ns() - start) // max(m, 1)
    f = np.ascontiguousarray(f, "<f8").reshape(m, n)
    code = np.broadcast_to(np.asarray(code, np.uint8), (m,))
    its = np.broadcast_to(np.asarray(its, "<u4"), (m,))
    return (struct.pack("<II", m, n) + f.tobytes() + np.full(m, each, "<u8").tobytes()
            + np.ascontiguousarray(its).tobytes() + np.ascontiguousarray(code).tobytes())


def serve(solve, batch=False, description="a cablebench_plugin method"):
    """Answers cablebench's frames on stdin/stdout until stdin closes."""
    stdin, stdout = sys.stdin.buffer, sys.stdout.buffer
    sys.stdout = sys.stderr
    handle = _solve_batch if batch else _solve_per_pose
    while True:
        frame = read_frame(stdin)
        if frame is None:
            return
        kind, payload = frame
        if kind == HELLO:
            (version,) = struct.unpack_from("<I", payload, 0)
            if version != PROTOCOL_VERSION:
                write_frame(stdout, ERROR, f"this helper speaks protocol {PROTOCOL_VERSION}, "
                                           f"not {version}".encode())
                return
            write_frame(stdout, READY, struct.pack("<I", PROTOCOL_VERSION) + description.encode())
        elif kind == SOLVE:
            try:
                write_frame(stdout, ANSWER, handle(solve, payload))
            except Exception:
                write_frame(stdout, ERROR, traceback.format_exc().encode())
                return
        else:
            write_frame(stdout, ERROR, f"unexpected frame kind {kind}".encode())
            return
