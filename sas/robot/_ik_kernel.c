/* One iteration of the whole-body damped least-squares IK (sas.robot.ik), compiled.

   Why in C: the step runs every control period, and in Python it is about ninety numpy calls
   on matrices of at most 12 x 16, each costing more in dispatch than in arithmetic; the step
   was a quarter of a simulated run's wall time. Pinocchio still computes the kinematics (the
   caller runs its joint-Jacobian pass and frame placements); this file does what follows, as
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

   A plan (`plan`, once per set of arms) copies the task's joints, limits, gains and settings
   and holds live views of Pinocchio's joint Jacobians and of the frames' placements, so that
   a step (`step`) reads only q and the targets. Arrays come in through the buffer protocol
   (any strides, float64 or int64) and the result is written into the caller's copy of q, so
   this needs no numpy headers to build. */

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

/* v shortened to length `limit` if it is longer. */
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
    int b = m + k;
    double GB[MAX_ROWS * MAX_ROWS], yb[MAX_ROWS];
    times(J, m, n, p, y); /* J p: the first m entries of B p too */
    memcpy(yb, y, sizeof(double) * m);
    cholesky_solve(exact, m, y);
    add_transposed(J, m, n, y, 1.0, step);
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
    for (int r = 0; r < k; r++) yb[m + r] = unit[r] ? p[locked[r]] : 0.0;
    cholesky_solve(GB, b, yb);
    add_transposed(J, m, n, yb, -1.0, step);
    for (int r = 0; r < k; r++)
        if (unit[r]) step[locked[r]] -= yb[m + r];
    return 0;
}

/* The scalars' order in the plan (see sas.robot.ik.WholeBodyIK._kernel_plan). */
enum {
    S_DAMPING, S_PROJECTOR_DAMPING, S_MAX_STEP_M, S_MAX_STEP_RAD,
    S_TORSO_GAIN, S_SHOULDER_GAIN, S_RANGE_GAIN,
    S_ELBOW_GAIN, S_ELBOW_RADIUS, S_ELBOW_MARGIN, S_COUNT
};

/* ---- The plan: what a step of a given set of arms reads besides q and the targets. ---- */

#define MAX_FRAMES (2 * MAX_HANDS + 1) /* the hands, the sphere's centre, the elbows */

/* Joints of a task: column among the active ones, index in q, and two numbers (the free
   range's ends, or the natural angle in `low`). */
typedef struct {
    int count;
    int column[MAX_COLS], index[MAX_COLS];
    double low[MAX_COLS], high[MAX_COLS];
} JointRows;

typedef struct {
    int n, nv, hands, elbows; /* frames: hands, then the centre, then the elbows */
    int active[MAX_COLS];
    double low[MAX_COLS], high[MAX_COLS];
    JointRows torso, shoulder, range;
    double S[S_COUNT];
    double offset[3]; /* the sphere's centre in its frame */
    unsigned char support[MAX_FRAMES][MAX_FULL]; /* the columns a frame moves with */
    /* Pinocchio's joint Jacobians (data.J, world frame) and frame placements (data.oMf),
       held as live views: the step reads them as the caller's kinematics pass left them. */
    Array jacobians;
    Array position[MAX_FRAMES], rotation[MAX_FRAMES];
} Plan;

static const char *PLAN = "sas.robot._ik_kernel.Plan";

static void drop_plan(Plan *plan) {
    release(&plan->jacobians);
    for (int f = 0; f < MAX_FRAMES; f++) {
        release(&plan->position[f]);
        release(&plan->rotation[f]);
    }
    PyMem_Free(plan);
}

static void plan_capsule_gone(PyObject *capsule) {
    drop_plan((Plan *)PyCapsule_GetPointer(capsule, PLAN));
}

/* Copy a 1-D array of `count` entries into `out` (float64) or `index_out` (int64). */
static int copy_vector(PyObject *obj, Py_ssize_t count, double *out, int *index_out,
                       const char *what) {
    Array a;
    if (take(obj, &a, 1, index_out ? 'i' : 'd', 0, what) < 0) return -1;
    if (count >= 0 && expect(&a, count, 1, what) < 0) {
        release(&a);
        return -1;
    }
    for (Py_ssize_t i = 0; i < a.rows; i++) {
        if (index_out)
            index_out[i] = (int)index_at(&a, i);
        else
            out[i] = at(&a, i, 0);
    }
    release(&a);
    return 0;
}

static Py_ssize_t length_of(PyObject *obj) {
    Py_ssize_t size = PyObject_Length(obj);
    if (size > MAX_COLS) {
        PyErr_SetString(PyExc_ValueError, "IK kernel: too many joints");
        return -1;
    }
    return size;
}

/* rows (columns, indices, low[, high]) from the next 3 or 4 entries of `items`. */
static int joint_rows(PyObject **items, int with_high, JointRows *rows, const char *task) {
    Py_ssize_t count = length_of(items[0]);
    if (count < 0) return -1;
    rows->count = (int)count;
    if (copy_vector(items[0], count, NULL, rows->column, task) < 0 ||
        copy_vector(items[1], count, NULL, rows->index, task) < 0 ||
        copy_vector(items[2], count, rows->low, NULL, task) < 0 ||
        (with_high && copy_vector(items[3], count, rows->high, NULL, task) < 0))
        return -1;
    return 0;
}

static int read_plan(Plan *plan, PyObject *arrays, PyObject *jacobians, PyObject *frames,
                     int hands) {
    if (!PyTuple_Check(arrays) || PyTuple_GET_SIZE(arrays) != 16) {
        PyErr_SetString(PyExc_TypeError,
                        "IK kernel: the plan's arrays are (active, low, high, the torso's 4, "
                        "the shoulders' 3, the joint range's 4, scalars, centre offset)");
        return -1;
    }
    PyObject **item = &PyTuple_GET_ITEM(arrays, 0);
    Py_ssize_t n = length_of(item[0]);
    if (n < 0) return -1;
    plan->n = (int)n;
    if (take(jacobians, &plan->jacobians, 2, 'd', 0, "joint jacobians") < 0) return -1;
    plan->nv = (int)plan->jacobians.cols;
    if (plan->jacobians.rows != 6 || plan->nv > MAX_FULL) {
        PyErr_SetString(PyExc_ValueError, "IK kernel: joint jacobians must be (6, nv)");
        return -1;
    }
    if (copy_vector(item[0], n, NULL, plan->active, "active") < 0 ||
        copy_vector(item[1], n, plan->low, NULL, "low") < 0 ||
        copy_vector(item[2], n, plan->high, NULL, "high") < 0 ||
        joint_rows(item + 3, 1, &plan->torso, "torso bounds") < 0 ||
        joint_rows(item + 7, 0, &plan->shoulder, "shoulder posture") < 0 ||
        joint_rows(item + 10, 1, &plan->range, "joint range") < 0 ||
        copy_vector(item[14], S_COUNT, plan->S, NULL, "scalars") < 0 ||
        copy_vector(item[15], 3, plan->offset, NULL, "centre offset") < 0)
        return -1;
    for (int c = 0; c < plan->n; c++)
        if (plan->active[c] < 0 || plan->active[c] >= plan->nv) {
            PyErr_SetString(PyExc_ValueError, "IK kernel: an active index is out of range");
            return -1;
        }
    if (!PyTuple_Check(frames) || hands < 1 || hands > MAX_HANDS ||
        PyTuple_GET_SIZE(frames) < hands + 1 || PyTuple_GET_SIZE(frames) > 2 * hands + 1) {
        PyErr_SetString(PyExc_ValueError,
                        "IK kernel: frames are the hands, the centre, then the elbows");
        return -1;
    }
    plan->hands = hands;
    plan->elbows = (int)PyTuple_GET_SIZE(frames) - hands - 1;
    for (int f = 0; f < hands + 1 + plan->elbows; f++) {
        PyObject *frame = PyTuple_GET_ITEM(frames, f);
        if (!PyTuple_Check(frame) || PyTuple_GET_SIZE(frame) != 3) {
            PyErr_SetString(PyExc_TypeError,
                            "IK kernel: a frame is (position, rotation, support)");
            return -1;
        }
        int support[MAX_FULL];
        if (take(PyTuple_GET_ITEM(frame, 0), &plan->position[f], 1, 'd', 0, "frame position") < 0 ||
            expect(&plan->position[f], 3, 1, "frame position") < 0 ||
            take(PyTuple_GET_ITEM(frame, 1), &plan->rotation[f], 2, 'd', 0, "frame rotation") < 0 ||
            expect(&plan->rotation[f], 3, 3, "frame rotation") < 0 ||
            copy_vector(PyTuple_GET_ITEM(frame, 2), plan->nv, NULL, support, "support") < 0)
            return -1;
        for (int j = 0; j < plan->nv; j++) plan->support[f][j] = support[j] != 0;
    }
    return 0;
}

/* plan(arrays, jacobians, frames, hands) -> the plan of one set of arms (a capsule). */
static PyObject *ik_plan(PyObject *self, PyObject *args) {
    PyObject *arrays, *jacobians, *frames;
    int hands;
    (void)self;
    if (!PyArg_ParseTuple(args, "OOOi:plan", &arrays, &jacobians, &frames, &hands)) return NULL;
    Plan *plan = PyMem_Calloc(1, sizeof(Plan));
    if (!plan) return PyErr_NoMemory();
    if (read_plan(plan, arrays, jacobians, frames, hands) < 0) {
        drop_plan(plan);
        return NULL;
    }
    PyObject *capsule = PyCapsule_New(plan, PLAN, plan_capsule_gone);
    if (!capsule) drop_plan(plan);
    return capsule;
}

/* ---- The step. ---- */

/* Row r (0-2 linear, 3-5 angular) of frame f's Jacobian at coordinate j, in the frame's origin
   and the world's axes (Pinocchio's LOCAL_WORLD_ALIGNED): the joint Jacobians' world-frame
   columns, shifted to the frame's origin p (v_p = v_0 + w x p), zero off the frame's chain. */
static double frame_jacobian(const Plan *plan, int f, int r, int j) {
    if (!plan->support[f][j]) return 0.0;
    const Array *J = &plan->jacobians;
    if (r >= 3) return at(J, r, j);
    const Array *p = &plan->position[f];
    int a = (r + 1) % 3, b = (r + 2) % 3; /* (w x p)_r = w_a p_b - w_b p_a */
    return at(J, r, j) + at(J, 3 + a, j) * at(p, b, 0) - at(J, 3 + b, j) * at(p, a, 0);
}

/* The hands' rows of J over the active columns and their clipped errors; returns m. */
static int hand_task(const Plan *plan, PyObject *targets, double *J, double *e) {
    int n = plan->n, m = 0;
    for (int h = 0; h < plan->hands; h++) {
        PyObject *target = PyTuple_GET_ITEM(targets, h);
        if (!PyTuple_Check(target) || PyTuple_GET_SIZE(target) != 2) {
            PyErr_SetString(PyExc_TypeError,
                            "IK kernel: a target is (position, rotation or None)");
            return -1;
        }
        Array goal;
        if (take(PyTuple_GET_ITEM(target, 0), &goal, 1, 'd', 0, "target position") < 0)
            return -1;
        if (expect(&goal, 3, 1, "target position") < 0) {
            release(&goal);
            return -1;
        }
        const Array *pos = &plan->position[h], *rot = &plan->rotation[h];
        double linear[3];
        for (int k = 0; k < 3; k++) linear[k] = at(&goal, k, 0) - at(pos, k, 0);
        release(&goal);
        clip_norm3(linear, plan->S[S_MAX_STEP_M]);
        PyObject *goal_rotation = PyTuple_GET_ITEM(target, 1);
        int rows = goal_rotation == Py_None ? 3 : 6;
        for (int r = 0; r < rows; r++)
            for (int c = 0; c < n; c++) J[(m + r) * n + c] = frame_jacobian(plan, h, r, plan->active[c]);
        for (int k = 0; k < 3; k++) e[m + k] = linear[k];
        if (rows == 6) {
            Array goal_rot;
            if (take(goal_rotation, &goal_rot, 2, 'd', 0, "target rotation") < 0) return -1;
            if (expect(&goal_rot, 3, 3, "target rotation") < 0) {
                release(&goal_rot);
                return -1;
            }
            double R[9], angular[3];
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) {
                    double v = 0.0; /* (R_t R^T)_ij */
                    for (int k = 0; k < 3; k++) v += at(&goal_rot, i, k) * at(rot, j, k);
                    R[i * 3 + j] = v;
                }
            release(&goal_rot);
            log3(R, angular);
            clip_norm3(angular, plan->S[S_MAX_STEP_RAD]);
            for (int k = 0; k < 3; k++) e[m + 3 + k] = angular[k];
        }
        m += rows;
    }
    return m;
}

/* The elbow sphere's velocity (n): each elbow inside radius + margin pushed out radially,
   relative to the centre, which moves with the torso. */
static void elbow_sphere(const Plan *plan, double *velocity) {
    int n = plan->n, centre_frame = plan->hands;
    const Array *cr = &plan->rotation[centre_frame], *cp = &plan->position[centre_frame];
    double lever[3], centre[3];
    for (int i = 0; i < 3; i++) {
        double r = 0.0;
        for (int k = 0; k < 3; k++) r += at(cr, i, k) * plan->offset[k];
        lever[i] = r;
        centre[i] = at(cp, i, 0) + r;
    }
    for (int e = 0; e < plan->elbows; e++) {
        int f = plan->hands + 1 + e;
        double offset[3];
        for (int k = 0; k < 3; k++) offset[k] = at(&plan->position[f], k, 0) - centre[k];
        double distance = sqrt(offset[0] * offset[0] + offset[1] * offset[1] + offset[2] * offset[2]);
        double depth = plan->S[S_ELBOW_RADIUS] + plan->S[S_ELBOW_MARGIN] - distance;
        if (depth <= 0.0) continue; /* the usual case */
        double scale = distance > 1e-9 ? distance : 1e-9, row[MAX_COLS], length = 0.0;
        for (int c = 0; c < n; c++) {
            int j = plan->active[c];
            double w[3], r = 0.0;
            for (int k = 0; k < 3; k++) w[k] = frame_jacobian(plan, centre_frame, 3 + k, j);
            for (int k = 0; k < 3; k++) {
                /* the centre point's speed: the frame's, less lever x w */
                int a = (k + 1) % 3, b = (k + 2) % 3;
                double centre_speed =
                    frame_jacobian(plan, centre_frame, k, j) - (lever[a] * w[b] - lever[b] * w[a]);
                r += (offset[k] / scale) * (frame_jacobian(plan, f, k, j) - centre_speed);
            }
            row[c] = r;
            length += r * r;
        }
        double gain = plan->S[S_ELBOW_GAIN] * depth / (length > 1e-6 ? length : 1e-6);
        for (int c = 0; c < n; c++) velocity[c] += row[c] * gain;
    }
}

/* velocity[column] = gain * (clip(q[index], low, high) - q[index]) for each joint of `rows`. */
static void pull_into_range(const JointRows *rows, const Array *q, double gain, double *velocity) {
    for (int r = 0; r < rows->count; r++) {
        double value = at(q, rows->index[r], 0);
        velocity[rows->column[r]] = gain * (clip(value, rows->low[r], rows->high[r]) - value);
    }
}

static int run(const Plan *plan, Array *q, PyObject *targets) {
    int n = plan->n;
    const double *S = plan->S;
    double J[MAX_ROWS * MAX_COLS], e[MAX_ROWS];
    int m = hand_task(plan, targets, J, e);
    if (m < 0) return -1;

    /* The secondary tasks' velocities, summed as the Python tasks are: constraints are the
       torso bounds and the elbow sphere, preferences the shoulder posture and joint range. */
    double torso[MAX_COLS] = {0}, shoulder[MAX_COLS] = {0}, elbow[MAX_COLS] = {0},
           range[MAX_COLS] = {0};
    pull_into_range(&plan->torso, q, S[S_TORSO_GAIN], torso);
    for (int r = 0; r < plan->shoulder.count; r++)
        shoulder[plan->shoulder.column[r]] =
            S[S_SHOULDER_GAIN] * (plan->shoulder.low[r] - at(q, plan->shoulder.index[r], 0));
    pull_into_range(&plan->range, q, S[S_RANGE_GAIN], range);
    elbow_sphere(plan, elbow);
    double constraints[MAX_COLS] = {0}, preferences[MAX_COLS] = {0};
    int locked[MAX_COLS] = {0}, k = 0;
    for (int c = 0; c < n; c++) {
        double everything = torso[c] + shoulder[c] + elbow[c] + range[c];
        preferences[c] = shoulder[c] + range[c];
        constraints[c] = everything - preferences[c];
        if (torso[c] != 0.0) locked[k++] = c; /* the preferences keep off these */
    }
    if (m + k > MAX_ROWS) {
        PyErr_SetString(PyExc_ValueError, "IK kernel: too many rows");
        return -1;
    }

    /* The step, with joints carried past a limit saturated and the rest solved again. */
    double q_active[MAX_COLS], step[MAX_COLS], reached[MAX_COLS], unclipped[MAX_COLS];
    int saturated[MAX_COLS], beyond = 0;
    for (int c = 0; c < n; c++) q_active[c] = at(q, plan->active[c], 0);
    if (dls_step(J, m, n, e, constraints, preferences, locked, k, NULL, S[S_DAMPING],
                 S[S_PROJECTOR_DAMPING], step) < 0)
        goto singular;
    for (int c = 0; c < n; c++) {
        unclipped[c] = q_active[c] + step[c];
        reached[c] = clip(unclipped[c], plan->low[c], plan->high[c]);
        saturated[c] = reached[c] != unclipped[c];
        beyond |= saturated[c];
    }
    while (beyond) {
        double Jf[MAX_ROWS * MAX_COLS], ef[MAX_ROWS], cf[MAX_COLS], pf[MAX_COLS];
        double held_step[MAX_COLS], free_step[MAX_COLS];
        for (int c = 0; c < n; c++) {
            held_step[c] = saturated[c] ? reached[c] - q_active[c] : 0.0;
            cf[c] = saturated[c] ? 0.0 : constraints[c];
            pf[c] = saturated[c] ? 0.0 : preferences[c];
        }
        for (int r = 0; r < m; r++) {
            double moved = 0.0;
            for (int c = 0; c < n; c++) {
                moved += J[r * n + c] * held_step[c];
                Jf[r * n + c] = saturated[c] ? 0.0 : J[r * n + c];
            }
            ef[r] = e[r] - moved;
        }
        if (dls_step(Jf, m, n, ef, cf, pf, locked, k, saturated, S[S_DAMPING],
                     S[S_PROJECTOR_DAMPING], free_step) < 0)
            goto singular;
        beyond = 0;
        for (int c = 0; c < n; c++) {
            step[c] = saturated[c] ? held_step[c] : free_step[c];
            unclipped[c] = q_active[c] + step[c];
            reached[c] = clip(unclipped[c], plan->low[c], plan->high[c]);
            if (!saturated[c] && reached[c] != unclipped[c]) {
                saturated[c] = 1;
                beyond = 1;
            }
        }
    }
    double *out = (double *)q->view.buf;
    for (int c = 0; c < n; c++) out[plan->active[c] * q->row_step] = reached[c];
    return 0;
singular:
    PyErr_SetString(PyExc_ArithmeticError,
                    "IK kernel: a damped system was not positive definite (NaN or zero damping)");
    return -1;
}

/* step(plan, q, targets): one iteration, written into q's active coordinates. */
static PyObject *ik_step(PyObject *self, PyObject *args) {
    PyObject *capsule, *q_obj, *targets;
    (void)self;
    if (!PyArg_ParseTuple(args, "OOO:step", &capsule, &q_obj, &targets)) return NULL;
    Plan *plan = PyCapsule_GetPointer(capsule, PLAN);
    if (!plan) return NULL;
    if (!PyTuple_Check(targets) || PyTuple_GET_SIZE(targets) != plan->hands) {
        PyErr_Format(PyExc_TypeError, "IK kernel: targets must be a tuple of %d", plan->hands);
        return NULL;
    }
    Array q;
    if (take(q_obj, &q, 1, 'd', 1, "q") < 0) return NULL;
    int failed = expect(&q, plan->nv, 1, "q") < 0 || run(plan, &q, targets) < 0;
    release(&q);
    if (failed) return NULL;
    Py_RETURN_NONE;
}

static PyMethodDef methods[] = {
    {"plan", ik_plan, METH_VARARGS,
     "plan(arrays, jacobians, frames, hands): what the steps of one set of arms read besides "
     "q and the targets (see sas.robot.ik.WholeBodyIK)."},
    {"step", ik_step, METH_VARARGS,
     "step(plan, q, targets): one DLS iteration, written into q's active coordinates."},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT,
    .m_name = "_ik_kernel",
    .m_doc = "The whole-body IK's step, compiled (see sas.robot.ik).",
    .m_size = -1,
    .m_methods = methods,
};

PyMODINIT_FUNC PyInit__ik_kernel(void) { return PyModule_Create(&module); }
