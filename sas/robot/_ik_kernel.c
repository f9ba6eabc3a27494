/* One iteration of the whole-body damped least-squares IK (sas.robot.ik), compiled.

   Why in C: the step runs every control period, and in Python it is about ninety numpy calls
   on matrices of at most 12 x 16, each costing more in dispatch than in arithmetic; the step
   was a quarter of a simulated run's wall time. Pinocchio still computes the kinematics (the
   Python side passes its frame Jacobians and placements); this file does what follows, as
   sas/robot/ik.py's docstring writes it:

     e   = [p_t - p ; log3(R_t R^T)] per active hand, each part clipped in length
     v   = the secondary tasks' joint velocities (torso bounds, shoulder posture, elbow sphere,
           joint range), summed into the constraints' and the preferences' parts
     dq  = J^T (J J^T + l^2 I)^-1 e + N1 (v_c + v_p) + (N2 - N1) v_p
     N1  = I - J^T (J J^T + d^2 I)^-1 J            (d tiny: the nearly exact projector)
     N2  = the same for J stacked with the rows of the torso joints the bounds pull back
     q  <- clip(q + dq), joints carried past a limit saturated and the rest solved again.

   The projections are applied as matrix-vector products (v - J^T (...)^-1 (J v)), never
   formed. Every system is a Gram matrix plus a positive multiple of the identity, so it is
   symmetric positive definite and Cholesky solves it.

   Arrays come in through the buffer protocol (any strides, float64 or int64) and the result
   is written into the caller's copy of q, so this needs no numpy headers to build. */

#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <string.h>

/* Sizes this kernel handles: hands' rows (6 per arm) plus locked torso rows, active columns. */
#define MAX_ROWS 32
#define MAX_COLS 64
#define MAX_HANDS 4
#define MAX_FULL 128 /* a robot's velocity coordinates (Pinocchio nv) */

/* A strided float64 or int64 array read through the buffer protocol. */
typedef struct {
    Py_buffer view;
    Py_ssize_t rows, cols; /* a vector has cols == 1 */
    Py_ssize_t row_step, col_step; /* in elements */
    int held;
} Array;

static void release(Array *a) {
    if (a->held) {
        PyBuffer_Release(&a->view);
        a->held = 0;
    }
}

/* Take `obj` as an array of `dims` (1 or 2) dimensions of 8-byte items of `kind` ('d' for
   float64, 'i' for int64); `writable` for the result. Sets a Python error on failure. */
static int take(PyObject *obj, Array *a, int dims, char kind, int writable, const char *what) {
    int flags = PyBUF_STRIDES | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0);
    memset(a, 0, sizeof(*a));
    if (PyObject_GetBuffer(obj, &a->view, flags) < 0) {
        PyErr_Format(PyExc_TypeError, "IK kernel: %s is not an array", what);
        return -1;
    }
    a->held = 1;
    const char *format = a->view.format ? a->view.format : "B";
    if (*format == '<' || *format == '=' || *format == '@') format++;
    int ok_kind = kind == 'd' ? strcmp(format, "d") == 0
                              : (strcmp(format, "l") == 0 || strcmp(format, "q") == 0);
    if (!ok_kind || a->view.itemsize != 8 || a->view.ndim != dims) {
        PyErr_Format(PyExc_TypeError, "IK kernel: %s must be a %d-D %s array", what, dims,
                     kind == 'd' ? "float64" : "int64");
        release(a);
        return -1;
    }
    for (int k = 0; k < dims; k++) {
        if (a->view.strides[k] % 8 != 0) {
            PyErr_Format(PyExc_ValueError, "IK kernel: %s is not aligned", what);
            release(a);
            return -1;
        }
    }
    a->rows = a->view.shape[0];
    a->row_step = a->view.strides[0] / 8;
    a->cols = dims == 2 ? a->view.shape[1] : 1;
    a->col_step = dims == 2 ? a->view.strides[1] / 8 : 0;
    return 0;
}

static inline double at(const Array *a, Py_ssize_t i, Py_ssize_t j) {
    return ((const double *)a->view.buf)[i * a->row_step + j * a->col_step];
}

static inline long long index_at(const Array *a, Py_ssize_t i) {
    return ((const long long *)a->view.buf)[i * a->row_step];
}

static int expect(const Array *a, Py_ssize_t rows, Py_ssize_t cols, const char *what) {
    if (a->rows == rows && a->cols == cols) return 0;
    if (cols == 1)
        PyErr_Format(PyExc_ValueError, "IK kernel: %s has shape (%zd,), not (%zd,)", what,
                     a->rows, rows);
    else
        PyErr_Format(PyExc_ValueError, "IK kernel: %s has shape (%zd, %zd), not (%zd, %zd)",
                     what, a->rows, a->cols, rows, cols);
    return -1;
}

/* numpy's minimum(maximum(x, low), high): a NaN stays a NaN (C's fmin and fmax drop it). */
static inline double clip(double x, double low, double high) {
    double y = x < low ? low : x;
    return y > high ? high : y;
}

/* v shortened to length `limit` if it is longer (sas.robot.ik_linalg.clip_norm). */
static void clip_norm3(double v[3], double limit) {
    double length = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(length <= limit)) {
        double scale = limit / length;
        for (int k = 0; k < 3; k++) v[k] *= scale;
    }
}

/* The rotation vector of R (3x3, row-major): Pinocchio's log3, by the angle from atan2 of
   sin and cos (accurate at small angles, where acos of the trace is not) and, within 1e-3 of
   pi, where R - R^T vanishes, the axis from the symmetric part. */
static void log3(const double R[9], double w[3]) {
    double vee[3] = {R[7] - R[5], R[2] - R[6], R[3] - R[1]}; /* 2 sin(t) axis */
    double s = 0.5 * sqrt(vee[0] * vee[0] + vee[1] * vee[1] + vee[2] * vee[2]);
    double c = 0.5 * (R[0] + R[4] + R[8] - 1.0);
    double theta = atan2(s, c);
    if (theta > M_PI - 1e-3) {
        double one_minus_c = 1.0 - c;
        int i = 0;
        if (R[4] > R[0]) i = 1;
        if (R[8] > R[i * 4]) i = 2;
        double axis[3];
        double diagonal = (R[i * 4] - c) / one_minus_c;
        axis[i] = sqrt(diagonal > 0.0 ? diagonal : 0.0);
        for (int j = 0; j < 3; j++)
            if (j != i) axis[j] = 0.5 * (R[i * 3 + j] + R[j * 3 + i]) / (one_minus_c * axis[i]);
        double sign = axis[0] * vee[0] + axis[1] * vee[1] + axis[2] * vee[2] < 0.0 ? -1.0 : 1.0;
        for (int j = 0; j < 3; j++) w[j] = sign * theta * axis[j];
        return;
    }
    double factor = theta < 1e-6 ? 0.5 * (1.0 + theta * theta / 6.0) : 0.5 * theta / s;
    for (int j = 0; j < 3; j++) w[j] = factor * vee[j];
}

/* In-place Cholesky of the SPD matrix A (n x n, row-major, lower triangle used). */
static int cholesky(double *A, int n) {
    for (int j = 0; j < n; j++) {
        double d = A[j * n + j];
        for (int k = 0; k < j; k++) d -= A[j * n + k] * A[j * n + k];
        if (!(d > 0.0)) return -1;
        double l = sqrt(d);
        A[j * n + j] = l;
        for (int i = j + 1; i < n; i++) {
            double v = A[i * n + j];
            for (int k = 0; k < j; k++) v -= A[i * n + k] * A[j * n + k];
            A[i * n + j] = v / l;
        }
    }
    return 0;
}

/* x <- A^-1 x for the factor L of A (from cholesky). */
static void cholesky_solve(const double *L, int n, double *x) {
    for (int i = 0; i < n; i++) {
        double v = x[i];
        for (int k = 0; k < i; k++) v -= L[i * n + k] * x[k];
        x[i] = v / L[i * n + i];
    }
    for (int i = n - 1; i >= 0; i--) {
        double v = x[i];
        for (int k = i + 1; k < n; k++) v -= L[k * n + i] * x[k];
        x[i] = v / L[i * n + i];
    }
}

/* Lower triangle of J J^T (m x m) for J (m x n), row-major. */
static void gram(const double *J, int m, int n, double *G) {
    for (int i = 0; i < m; i++)
        for (int j = 0; j <= i; j++) {
            double g = 0.0;
            for (int k = 0; k < n; k++) g += J[i * n + k] * J[j * n + k];
            G[i * m + j] = g;
        }
}

/* The Cholesky factor of G + damping^2 I (lower triangles, m x m). */
static int damped_factor(const double *G, int m, double damping, double *L) {
    for (int i = 0; i < m; i++) {
        for (int j = 0; j <= i; j++) L[i * m + j] = G[i * m + j];
        L[i * m + i] += damping * damping;
    }
    return cholesky(L, m);
}

/* y (m) = J v, for J (m x n). */
static void times(const double *J, int m, int n, const double *v, double *y) {
    for (int i = 0; i < m; i++) {
        double r = 0.0;
        for (int k = 0; k < n; k++) r += J[i * n + k] * v[k];
        y[i] = r;
    }
}

/* out (n) += sign * J^T y, for J (m x n). */
static void add_transposed(const double *J, int m, int n, const double *y, double sign,
                           double *out) {
    for (int k = 0; k < n; k++) {
        double r = 0.0;
        for (int i = 0; i < m; i++) r += J[i * n + k] * y[i];
        out[k] += sign * r;
    }
}

/* The damped step J# e + N1 (c + p) + (N2 - N1) p over the columns of J (m x n); `locked`
   (k columns) are the unit rows stacked under J for N2, left zero where `saturated` (or
   NULL) marks the column. One Gram matrix serves every system. */
static int dls_step(const double *J, int m, int n, const double *e, const double *c,
                    const double *p, const int *locked, int k, const int *saturated,
                    double damping, double projector_damping, double *step) {
    double G[MAX_ROWS * MAX_ROWS], damped[MAX_ROWS * MAX_ROWS], exact[MAX_ROWS * MAX_ROWS];
    double y[MAX_ROWS], w[MAX_COLS] = {0};
    gram(J, m, n, G);
    if (damped_factor(G, m, damping, damped) < 0 ||
        damped_factor(G, m, projector_damping, exact) < 0)
        return -1;
    /* J^T (J J^T + l^2 I)^-1 e */
    memcpy(y, e, sizeof(double) * m);
    cholesky_solve(damped, m, y);
    int preferring = 0;
    for (int q = 0; q < n; q++) {
        w[q] = c[q] + p[q];
        step[q] = w[q];
        preferring |= p[q] != 0.0;
    }
    add_transposed(J, m, n, y, 1.0, step);
    /* N1 (c + p) = (c + p) - J^T (J J^T + d^2 I)^-1 J (c + p) */
    times(J, m, n, w, y);
    cholesky_solve(exact, m, y);
    add_transposed(J, m, n, y, -1.0, step);
    if (k == 0 || !preferring) return 0;
    /* (N2 - N1) p = J^T (J J^T + d^2 I)^-1 J p - B^T (B B^T + d^2 I)^-1 B p, B = [J; L] with
       L the locked unit rows: B B^T = [[J J^T, J L^T], [L J^T, L L^T]] */
    times(J, m, n, p, y);
    cholesky_solve(exact, m, y);
    add_transposed(J, m, n, y, 1.0, step);
    int b = m + k;
    double GB[MAX_ROWS * MAX_ROWS], yb[MAX_ROWS];
    int unit[MAX_ROWS];
    for (int r = 0; r < k; r++) unit[r] = !saturated || !saturated[locked[r]];
    for (int i = 0; i < m; i++)
        for (int j = 0; j <= i; j++) GB[i * b + j] = G[i * m + j];
    for (int r = 0; r < k; r++) {
        for (int j = 0; j < m; j++) GB[(m + r) * b + j] = unit[r] ? J[j * n + locked[r]] : 0.0;
        for (int s = 0; s <= r; s++)
            GB[(m + r) * b + m + s] = unit[r] && unit[s] && locked[r] == locked[s] ? 1.0 : 0.0;
    }
    for (int i = 0; i < b; i++) GB[i * b + i] += projector_damping * projector_damping;
    if (cholesky(GB, b) < 0) return -1;
    times(J, m, n, p, yb);
    for (int r = 0; r < k; r++) yb[m + r] = unit[r] ? p[locked[r]] : 0.0;
    cholesky_solve(GB, b, yb);
    add_transposed(J, m, n, yb, -1.0, step);
    for (int r = 0; r < k; r++)
        if (unit[r]) step[locked[r]] -= yb[m + r];
    return 0;
}

/* The plan tuple's entries (see sas.robot.ik.WholeBodyIK._kernel_plan). */
enum {
    P_ACTIVE, P_LOW, P_HIGH,
    P_TORSO_COLUMNS, P_TORSO_INDICES, P_TORSO_LOW, P_TORSO_HIGH,
    P_SHOULDER_COLUMNS, P_SHOULDER_INDICES, P_SHOULDER_NATURAL,
    P_RANGE_COLUMNS, P_RANGE_INDICES, P_RANGE_LOW, P_RANGE_HIGH,
    P_SCALARS, P_COUNT
};
enum {
    S_DAMPING, S_PROJECTOR_DAMPING, S_MAX_STEP_M, S_MAX_STEP_RAD,
    S_TORSO_GAIN, S_SHOULDER_GAIN, S_RANGE_GAIN,
    S_ELBOW_GAIN, S_ELBOW_RADIUS, S_ELBOW_MARGIN, S_COUNT
};

#define N_HELD (P_COUNT + 1 + 5 * MAX_HANDS + 4 + 2 * MAX_HANDS) /* the plan, q, hands, elbows */

typedef struct {
    Array a[N_HELD];
    int used;
} Held;

static Array *hold(Held *held) { return &held->a[held->used++]; }

static void release_all(Held *held) {
    for (int i = 0; i < held->used; i++) release(&held->a[i]);
}

/* The column of every active coordinate, -1 for a fixed one. */
static int active_columns(const Array *active, Py_ssize_t nv, int *column_of) {
    for (Py_ssize_t i = 0; i < nv; i++) column_of[i] = -1;
    for (Py_ssize_t c = 0; c < active->rows; c++) {
        long long index = index_at(active, c);
        if (index < 0 || index >= nv) {
            PyErr_SetString(PyExc_ValueError, "IK kernel: an active index is out of range");
            return -1;
        }
        column_of[index] = (int)c;
    }
    return 0;
}

static int run(PyObject *plan, PyObject *q_obj, PyObject *hands, PyObject *elbows, Held *held) {
    if (!PyTuple_Check(plan) || PyTuple_GET_SIZE(plan) != P_COUNT) {
        PyErr_SetString(PyExc_TypeError, "IK kernel: the plan is not a tuple of its entries");
        return -1;
    }
    Array *P[P_COUNT];
    static const char *names[P_COUNT] = {
        "active", "low", "high", "torso columns", "torso indices", "torso low", "torso high",
        "shoulder columns", "shoulder indices", "shoulder natural", "range columns",
        "range indices", "range low", "range high", "scalars"};
    for (int i = 0; i < P_COUNT; i++) {
        int integer = i == P_ACTIVE || i == P_TORSO_COLUMNS || i == P_TORSO_INDICES ||
                      i == P_SHOULDER_COLUMNS || i == P_SHOULDER_INDICES ||
                      i == P_RANGE_COLUMNS || i == P_RANGE_INDICES;
        P[i] = hold(held);
        if (take(PyTuple_GET_ITEM(plan, i), P[i], 1, integer ? 'i' : 'd', 0, names[i]) < 0)
            return -1;
    }
    Array *q = hold(held);
    if (take(q_obj, q, 1, 'd', 1, "q") < 0) return -1;
    Py_ssize_t nv = q->rows, n = P[P_ACTIVE]->rows;
    if (n > MAX_COLS || nv > MAX_FULL || expect(P[P_LOW], n, 1, "low") < 0 ||
        expect(P[P_HIGH], n, 1, "high") < 0 || expect(P[P_SCALARS], S_COUNT, 1, "scalars") < 0) {
        if (!PyErr_Occurred()) PyErr_SetString(PyExc_ValueError, "IK kernel: too many joints");
        return -1;
    }
    double S[S_COUNT];
    for (int i = 0; i < S_COUNT; i++) S[i] = at(P[P_SCALARS], i, 0);
    int column_of[MAX_FULL];
    if (active_columns(P[P_ACTIVE], nv, column_of) < 0) return -1;

    /* The hands' task: stacked Jacobian rows over the active columns, and the clipped errors. */
    if (!PyTuple_Check(hands) || PyTuple_GET_SIZE(hands) > MAX_HANDS) {
        PyErr_SetString(PyExc_TypeError, "IK kernel: hands must be a tuple (at most 4)");
        return -1;
    }
    double J[MAX_ROWS * MAX_COLS], e[MAX_ROWS];
    int m = 0;
    for (Py_ssize_t h = 0; h < PyTuple_GET_SIZE(hands); h++) {
        PyObject *hand = PyTuple_GET_ITEM(hands, h);
        if (!PyTuple_Check(hand) || PyTuple_GET_SIZE(hand) != 5) {
            PyErr_SetString(PyExc_TypeError,
                            "IK kernel: a hand is (jacobian, position, rotation, target "
                            "position, target rotation or None)");
            return -1;
        }
        Array *jac = hold(held), *pos = hold(held), *rot = hold(held), *goal = hold(held);
        if (take(PyTuple_GET_ITEM(hand, 0), jac, 2, 'd', 0, "hand jacobian") < 0 ||
            expect(jac, 6, nv, "hand jacobian") < 0 ||
            take(PyTuple_GET_ITEM(hand, 1), pos, 1, 'd', 0, "hand position") < 0 ||
            expect(pos, 3, 1, "hand position") < 0 ||
            take(PyTuple_GET_ITEM(hand, 2), rot, 2, 'd', 0, "hand rotation") < 0 ||
            expect(rot, 3, 3, "hand rotation") < 0 ||
            take(PyTuple_GET_ITEM(hand, 3), goal, 1, 'd', 0, "target position") < 0 ||
            expect(goal, 3, 1, "target position") < 0)
            return -1;
        PyObject *goal_rotation = PyTuple_GET_ITEM(hand, 4);
        int oriented = goal_rotation != Py_None;
        double linear[3];
        for (int k = 0; k < 3; k++) linear[k] = at(goal, k, 0) - at(pos, k, 0);
        clip_norm3(linear, S[S_MAX_STEP_M]);
        int rows = oriented ? 6 : 3;
        if (m + rows > MAX_ROWS) {
            PyErr_SetString(PyExc_ValueError, "IK kernel: too many hand rows");
            return -1;
        }
        for (int r = 0; r < rows; r++)
            for (Py_ssize_t c = 0; c < n; c++)
                J[(m + r) * n + c] = at(jac, r, index_at(P[P_ACTIVE], c));
        for (int k = 0; k < 3; k++) e[m + k] = linear[k];
        if (oriented) {
            Array *goal_rot = hold(held);
            if (take(goal_rotation, goal_rot, 2, 'd', 0, "target rotation") < 0 ||
                expect(goal_rot, 3, 3, "target rotation") < 0)
                return -1;
            double R[9], angular[3];
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) {
                    double r = 0.0; /* (R_t R^T)_ij */
                    for (int k = 0; k < 3; k++) r += at(goal_rot, i, k) * at(rot, j, k);
                    R[i * 3 + j] = r;
                }
            log3(R, angular);
            clip_norm3(angular, S[S_MAX_STEP_RAD]);
            for (int k = 0; k < 3; k++) e[m + 3 + k] = angular[k];
        }
        m += rows;
    }

    /* The secondary tasks' velocities, summed as the Python tasks are: constraints are the
       torso bounds and the elbow sphere, preferences the shoulder posture and joint range. */
    double torso[MAX_COLS] = {0}, shoulder[MAX_COLS] = {0}, elbow[MAX_COLS] = {0},
           range[MAX_COLS] = {0};
    const Array *tc = P[P_TORSO_COLUMNS], *ti = P[P_TORSO_INDICES];
    for (Py_ssize_t r = 0; r < tc->rows; r++) {
        double value = at(q, index_at(ti, r), 0);
        double held_in = clip(value, at(P[P_TORSO_LOW], r, 0), at(P[P_TORSO_HIGH], r, 0));
        torso[index_at(tc, r)] = S[S_TORSO_GAIN] * (held_in - value);
    }
    const Array *sc = P[P_SHOULDER_COLUMNS], *si = P[P_SHOULDER_INDICES];
    for (Py_ssize_t r = 0; r < sc->rows; r++)
        shoulder[index_at(sc, r)] =
            S[S_SHOULDER_GAIN] * (at(P[P_SHOULDER_NATURAL], r, 0) - at(q, index_at(si, r), 0));
    const Array *rc = P[P_RANGE_COLUMNS], *ri = P[P_RANGE_INDICES];
    for (Py_ssize_t r = 0; r < rc->rows; r++) {
        double value = at(q, index_at(ri, r), 0);
        double kept = clip(value, at(P[P_RANGE_LOW], r, 0), at(P[P_RANGE_HIGH], r, 0));
        range[index_at(rc, r)] = S[S_RANGE_GAIN] * (kept - value);
    }
    /* elbows = (centre frame jacobian, its rotation, its position, centre offset, ((elbow
       position, elbow jacobian), ...)): the elbows of the active arms. */
    if (!PyTuple_Check(elbows) || PyTuple_GET_SIZE(elbows) != 5 ||
        !PyTuple_Check(PyTuple_GET_ITEM(elbows, 4))) {
        PyErr_SetString(PyExc_TypeError,
                        "IK kernel: elbows is (centre jacobian, centre rotation, centre "
                        "position, centre offset, ((elbow position, elbow jacobian), ...))");
        return -1;
    }
    Array *cj = hold(held), *cr = hold(held), *cp = hold(held), *co = hold(held);
    if (take(PyTuple_GET_ITEM(elbows, 0), cj, 2, 'd', 0, "centre jacobian") < 0 ||
        expect(cj, 6, nv, "centre jacobian") < 0 ||
        take(PyTuple_GET_ITEM(elbows, 1), cr, 2, 'd', 0, "centre rotation") < 0 ||
        expect(cr, 3, 3, "centre rotation") < 0 ||
        take(PyTuple_GET_ITEM(elbows, 2), cp, 1, 'd', 0, "centre position") < 0 ||
        expect(cp, 3, 1, "centre position") < 0 ||
        take(PyTuple_GET_ITEM(elbows, 3), co, 1, 'd', 0, "centre offset") < 0 ||
        expect(co, 3, 1, "centre offset") < 0)
        return -1;
    double lever[3], centre[3];
    for (int i = 0; i < 3; i++) {
        double r = 0.0;
        for (int k = 0; k < 3; k++) r += at(cr, i, k) * at(co, k, 0);
        lever[i] = r;
        centre[i] = at(cp, i, 0) + r;
    }
    PyObject *arms = PyTuple_GET_ITEM(elbows, 4);
    if (PyTuple_GET_SIZE(arms) > MAX_HANDS) {
        PyErr_SetString(PyExc_ValueError, "IK kernel: too many elbows");
        return -1;
    }
    for (Py_ssize_t a = 0; a < PyTuple_GET_SIZE(arms); a++) {
        PyObject *pair = PyTuple_GET_ITEM(arms, a);
        Array *ep = hold(held), *ej = hold(held);
        if (!PyTuple_Check(pair) || PyTuple_GET_SIZE(pair) != 2) {
            PyErr_SetString(PyExc_TypeError, "IK kernel: an elbow is (position, jacobian)");
            return -1;
        }
        if (take(PyTuple_GET_ITEM(pair, 0), ep, 1, 'd', 0, "elbow position") < 0 ||
            expect(ep, 3, 1, "elbow position") < 0 ||
            take(PyTuple_GET_ITEM(pair, 1), ej, 2, 'd', 0, "elbow jacobian") < 0 ||
            expect(ej, 6, nv, "elbow jacobian") < 0)
            return -1;
        double offset[3];
        for (int k = 0; k < 3; k++) offset[k] = at(ep, k, 0) - centre[k];
        double distance = sqrt(offset[0] * offset[0] + offset[1] * offset[1] + offset[2] * offset[2]);
        double depth = S[S_ELBOW_RADIUS] + S[S_ELBOW_MARGIN] - distance;
        if (depth <= 0.0) continue; /* the usual case */
        double scale = distance > 1e-9 ? distance : 1e-9, row[MAX_COLS], length = 0.0;
        for (Py_ssize_t c = 0; c < n; c++) {
            Py_ssize_t j = index_at(P[P_ACTIVE], c);
            double r = 0.0;
            for (int k = 0; k < 3; k++) {
                /* the centre point's linear Jacobian: J_c[:3] - [lever]x J_c[3:] */
                double w0 = at(cj, 3, j), w1 = at(cj, 4, j), w2 = at(cj, 5, j);
                double cross = k == 0 ? lever[1] * w2 - lever[2] * w1
                             : k == 1 ? lever[2] * w0 - lever[0] * w2
                                      : lever[0] * w1 - lever[1] * w0;
                double centre_speed = at(cj, k, j) - cross;
                r += (offset[k] / scale) * (at(ej, k, j) - centre_speed);
            }
            row[c] = r;
            length += r * r;
        }
        double gain = S[S_ELBOW_GAIN] * depth / (length > 1e-6 ? length : 1e-6);
        for (Py_ssize_t c = 0; c < n; c++) elbow[c] += row[c] * gain;
    }
    double constraints[MAX_COLS], preferences[MAX_COLS];
    int locked[MAX_COLS], k = 0;
    for (Py_ssize_t c = 0; c < n; c++) {
        double everything = torso[c] + shoulder[c] + elbow[c] + range[c];
        preferences[c] = shoulder[c] + range[c];
        constraints[c] = everything - preferences[c];
        if (torso[c] != 0.0) locked[k++] = (int)c; /* the preferences keep off these */
    }
    if (m + k > MAX_ROWS) {
        PyErr_SetString(PyExc_ValueError, "IK kernel: too many rows");
        return -1;
    }

    /* The step, with joints carried past a limit saturated and the rest solved again. */
    double q_active[MAX_COLS], low[MAX_COLS], high[MAX_COLS], step[MAX_COLS];
    double reached[MAX_COLS], unclipped[MAX_COLS];
    int saturated[MAX_COLS], beyond = 0;
    for (Py_ssize_t c = 0; c < n; c++) {
        q_active[c] = at(q, index_at(P[P_ACTIVE], c), 0);
        low[c] = at(P[P_LOW], c, 0);
        high[c] = at(P[P_HIGH], c, 0);
    }
    if (dls_step(J, m, (int)n, e, constraints, preferences, locked, k, NULL, S[S_DAMPING],
                 S[S_PROJECTOR_DAMPING], step) < 0)
        goto singular;
    for (Py_ssize_t c = 0; c < n; c++) {
        unclipped[c] = q_active[c] + step[c];
        reached[c] = clip(unclipped[c], low[c], high[c]);
        saturated[c] = reached[c] != unclipped[c];
        beyond |= saturated[c];
    }
    while (beyond) {
        double Jf[MAX_ROWS * MAX_COLS], ef[MAX_ROWS], cf[MAX_COLS], pf[MAX_COLS];
        double held_step[MAX_COLS];
        for (Py_ssize_t c = 0; c < n; c++) {
            held_step[c] = saturated[c] ? reached[c] - q_active[c] : 0.0;
            cf[c] = saturated[c] ? 0.0 : constraints[c];
            pf[c] = saturated[c] ? 0.0 : preferences[c];
        }
        for (int r = 0; r < m; r++) {
            double moved = 0.0;
            for (Py_ssize_t c = 0; c < n; c++) {
                moved += J[r * n + c] * held_step[c];
                Jf[r * n + c] = saturated[c] ? 0.0 : J[r * n + c];
            }
            ef[r] = e[r] - moved;
        }
        double free_step[MAX_COLS];
        if (dls_step(Jf, m, (int)n, ef, cf, pf, locked, k, saturated, S[S_DAMPING],
                     S[S_PROJECTOR_DAMPING], free_step) < 0)
            goto singular;
        beyond = 0;
        for (Py_ssize_t c = 0; c < n; c++) {
            step[c] = saturated[c] ? held_step[c] : free_step[c];
            unclipped[c] = q_active[c] + step[c];
            reached[c] = clip(unclipped[c], low[c], high[c]);
            if (!saturated[c] && reached[c] != unclipped[c]) {
                saturated[c] = 1;
                beyond = 1;
            }
        }
    }
    {
        double *out = (double *)q->view.buf;
        for (Py_ssize_t c = 0; c < n; c++) out[index_at(P[P_ACTIVE], c) * q->row_step] = reached[c];
    }
    return 0;
singular:
    PyErr_SetString(PyExc_ArithmeticError,
                    "IK kernel: a damped system was not positive definite (NaN or zero damping)");
    return -1;
}

static PyObject *ik_step(PyObject *self, PyObject *args) {
    PyObject *plan, *q, *hands, *elbows;
    (void)self;
    if (!PyArg_ParseTuple(args, "OOOO:step", &plan, &q, &hands, &elbows)) return NULL;
    Held held;
    held.used = 0;
    int failed = run(plan, q, hands, elbows, &held);
    release_all(&held);
    if (failed) return NULL;
    Py_RETURN_NONE;
}

static PyMethodDef methods[] = {
    {"step", ik_step, METH_VARARGS,
     "step(plan, q, hands, elbows): one DLS iteration, written into q's active coordinates "
     "(see sas.robot.ik)."},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT,
    .m_name = "_ik_kernel",
    .m_doc = "The whole-body IK's step, compiled (see sas.robot.ik).",
    .m_size = -1,
    .m_methods = methods,
};

PyMODINIT_FUNC PyInit__ik_kernel(void) { return PyModule_Create(&module); }
