/* The unconstrained 2-norm f = W^T (W W^T)^-1 w as a cablebench external method in C,
 * speaking protocol version 1 (plugins/PROTOCOL.md) with no helper: the frames, the
 * handshake and the answer written by hand.
 *
 * Build: cc -O2 -o p2 plugins/c/p2.c -lm
 * Per pose: A = W W^T (6 x 6), its Cholesky factor, y = A^-1 w, f = W^T y. A pivot at or
 * below 1e-12 of the largest diagonal entry means W has rank < 6 (status 5). The time of
 * each pose is measured with CLOCK_MONOTONIC around its solve. Assumes a little-endian
 * host (checked at start). */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { HELLO = 1, READY = 2, SOLVE = 3, ANSWER = 4, ERROR = 5, VERSION = 1 };

static int read_all(void *buf, size_t len) { return fread(buf, 1, len, stdin) == len; }

static void write_frame(uint32_t kind, const void *payload, uint64_t len) {
    fwrite("CBXP", 1, 4, stdout);
    fwrite(&kind, 4, 1, stdout);
    fwrite(&len, 8, 1, stdout);
    fwrite(payload, 1, len, stdout);
    fflush(stdout);
}

static void fail(const char *message) {
    write_frame(ERROR, message, strlen(message));
    exit(1);
}

static uint64_t now_ns(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (uint64_t)t.tv_sec * 1000000000u + (uint64_t)t.tv_nsec;
}

/* f = W^T (W W^T)^-1 w for one pose; W row-major 6 x n. Returns the status code. */
static uint8_t solve_pose(const double *W, const double *w, uint32_t n, double *f) {
    double a[6][6], y[6], largest = 0.0;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j <= i; j++) {
            double s = 0.0;
            for (uint32_t k = 0; k < n; k++) s += W[i * n + k] * W[j * n + k];
            a[i][j] = s;
        }
    for (int i = 0; i < 6; i++) largest = fmax(largest, a[i][i]);
    for (int j = 0; j < 6; j++) { /* Cholesky, lower triangle in place */
        double d = a[j][j];
        for (int k = 0; k < j; k++) d -= a[j][k] * a[j][k];
        if (!(d > 1e-12 * largest)) {
            for (uint32_t k = 0; k < n; k++) f[k] = NAN;
            return 5;
        }
        a[j][j] = sqrt(d);
        for (int i = j + 1; i < 6; i++) {
            double s = a[i][j];
            for (int k = 0; k < j; k++) s -= a[i][k] * a[j][k];
            a[i][j] = s / a[j][j];
        }
    }
    for (int i = 0; i < 6; i++) { /* L z = w */
        double s = w[i];
        for (int k = 0; k < i; k++) s -= a[i][k] * y[k];
        y[i] = s / a[i][i];
    }
    for (int i = 5; i >= 0; i--) { /* L^T y = z */
        double s = y[i];
        for (int k = i + 1; k < 6; k++) s -= a[k][i] * y[k];
        y[i] = s / a[i][i];
    }
    for (uint32_t k = 0; k < n; k++) {
        double s = 0.0;
        for (int i = 0; i < 6; i++) s += W[i * n + k] * y[i];
        f[k] = s;
    }
    return 0;
}

int main(void) {
    const uint16_t probe = 1;
    if (*(const uint8_t *)&probe != 1) fail("this plugin needs a little-endian host");
    for (;;) {
        char magic[4];
        uint32_t kind;
        uint64_t len;
        if (!read_all(magic, 4)) return 0; /* stdin closed: the run is over */
        if (!read_all(&kind, 4) || !read_all(&len, 8) || memcmp(magic, "CBXP", 4) != 0)
            fail("a frame from cablebench was cut short or lacked CBXP");
        unsigned char *payload = malloc(len ? len : 1);
        if (!payload || !read_all(payload, len)) fail("could not read a frame's payload");
        if (kind == HELLO) {
            uint32_t version;
            memcpy(&version, payload, 4);
            if (version != VERSION) fail("this plugin speaks protocol version 1 only");
            const char ready[] = "\x01\0\0\0unconstrained 2-norm, C";
            write_frame(READY, ready, sizeof ready - 1);
        } else if (kind == SOLVE) {
            uint32_t m, n;
            memcpy(&m, payload, 4);
            memcpy(&n, payload + 4, 4);
            const double *W = (const double *)(payload + 8 + 8 * (size_t)m);
            const double *w = W + (size_t)m * 6 * n;
            size_t out_len = 8 + (size_t)m * (8 * n + 8 + 4 + 1);
            unsigned char *out = malloc(out_len);
            if (!out) fail("out of memory");
            memcpy(out, &m, 4);
            memcpy(out + 4, &n, 4);
            double *f = (double *)(out + 8);
            uint64_t *own = (uint64_t *)(out + 8 + 8 * (size_t)m * n);
            uint32_t *iterations = (uint32_t *)(own + m);
            uint8_t *status = (uint8_t *)(iterations + m);
            for (uint32_t p = 0; p < m; p++) {
                uint64_t start = now_ns();
                status[p] = solve_pose(W + (size_t)p * 6 * n, w + 6 * (size_t)p, n, f + (size_t)p * n);
                own[p] = now_ns() - start;
                iterations[p] = 0;
            }
            write_frame(ANSWER, out, out_len);
            free(out);
        } else {
            fail("unexpected frame kind");
        }
        free(payload);
    }
}
