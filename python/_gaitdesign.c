/* The Python module's native part (CPython C API and numpy over libgaitdesign): a run or an
 * analysis of a config text, solved in a thread of its own with the GIL released, stopped by
 * the stop flag when the calling thread sees Ctrl-C. The package (gaitdesign/__init__.py)
 * turns what it returns into its results. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <string.h>
#include <time.h>

#include "gaitdesign.h"

static PyObject *ConfigError, *SolveError;

/* One run in its thread: what it was given and what it returned. */
typedef struct {
    gd_config *cfg;
    gd_run_options o;
    int analyze;
    gd_results *res;
    int code;
    char err[4096];
    volatile sig_atomic_t stop;
    int done;
    pthread_mutex_t lock;
    pthread_cond_t cond;
} job;

static void *job_main(void *arg)
{
    job *j = arg;
    j->o.stop = &j->stop;
    j->code = j->analyze ? gd_analyze(j->cfg, &j->o, &j->res, j->err, sizeof j->err)
                         : gd_run(j->cfg, &j->o, &j->res, j->err, sizeof j->err);
    pthread_mutex_lock(&j->lock);
    j->done = 1;
    pthread_cond_signal(&j->cond);
    pthread_mutex_unlock(&j->lock);
    return NULL;
}

/* Waits up to 100 ms for the job; 1 when it has finished. */
static int job_wait(job *j)
{
    struct timespec t;
    clock_gettime(CLOCK_REALTIME, &t);
    t.tv_nsec += 100000000L;
    if (t.tv_nsec >= 1000000000L) {
        t.tv_sec++;
        t.tv_nsec -= 1000000000L;
    }
    pthread_mutex_lock(&j->lock);
    while (!j->done && pthread_cond_timedwait(&j->cond, &j->lock, &t) != ETIMEDOUT)
        ;
    int done = j->done;
    pthread_mutex_unlock(&j->lock);
    return done;
}

/* Runs the job in a thread; the calling thread, GIL released, looks for signals every 100 ms
 * (KeyboardInterrupt sets the stop flag, then waits for the run to end). Returns 0, or -1
 * with the Python error set (the signal's). */
static int job_run(job *j)
{
    pthread_t th;
    if (pthread_create(&th, NULL, job_main, j) != 0) {
        PyErr_SetString(PyExc_RuntimeError, "cannot start the solver's thread");
        return -1;
    }
    int interrupted = 0;
    for (;;) {
        PyThreadState *ts = PyEval_SaveThread();
        int done = job_wait(j);
        PyEval_RestoreThread(ts);
        if (done)
            break;
        if (!interrupted && PyErr_CheckSignals() < 0) {
            interrupted = 1;
            j->stop = 1;
        }
    }
    PyThreadState *ts = PyEval_SaveThread();
    pthread_join(th, NULL);
    PyEval_RestoreThread(ts);
    return interrupted ? -1 : 0;
}

static PyObject *new_array(const double *v, npy_intp n)
{
    PyObject *a = PyArray_SimpleNew(1, &n, NPY_DOUBLE);
    if (a && n)
        memcpy(PyArray_DATA((PyArrayObject *)a), v, (size_t)n * sizeof *v);
    return a;
}

/* Column c of a table as a list of str. */
static PyObject *text_list(const gd_table *t, int c)
{
    PyObject *v = PyList_New(t->n_rows);
    for (int r = 0; v && r < t->n_rows; r++) {
        PyObject *s = PyUnicode_FromString(t->cells[(size_t)r * t->n_cols + c]);
        if (!s)
            Py_CLEAR(v);
        else
            PyList_SET_ITEM(v, r, s);
    }
    return v;
}

/* A list of the strings f(res, k) for k < n, or NULL with the error set. */
static PyObject *str_list(const gd_results *res, int n, const char *(*f)(const gd_results *, int))
{
    PyObject *v = PyList_New(n);
    for (int k = 0; v && k < n; k++) {
        PyObject *s = PyUnicode_FromString(f(res, k));
        if (!s)
            Py_CLEAR(v);
        else
            PyList_SET_ITEM(v, k, s);
    }
    return v;
}

/* A table as {column: numpy array} (a column with text: a list of str). */
static PyObject *table_dict(const gd_table *t)
{
    double *col = PyMem_Malloc((size_t)(t->n_rows ? t->n_rows : 1) * sizeof *col);
    if (!col)
        return PyErr_NoMemory();
    PyObject *d = PyDict_New();
    for (int c = 0; d && col && c < t->n_cols; c++) {
        int text = 0;
        for (int r = 0; r < t->n_rows; r++) {
            col[r] = t->data[(size_t)r * t->n_cols + c];
            text |= isnan(col[r]) && strcmp(t->cells[(size_t)r * t->n_cols + c], "nan") != 0;
        }
        PyObject *v = text ? text_list(t, c) : new_array(col, t->n_rows);
        if (!v || PyDict_SetItemString(d, t->columns[c], v) < 0) {
            Py_XDECREF(v);
            Py_CLEAR(d);
            break;
        }
        Py_DECREF(v);
    }
    PyMem_Free(col);
    return d;
}

/* {table name: table_dict} of one gait. */
static PyObject *gait_tables(const gd_results *res, int g)
{
    PyObject *d = PyDict_New();
    const char *name;
    for (int k = 0; d && (name = gd_results_table_name(res, g, k)); k++) {
        gd_table t;
        char err[512];
        if (gd_results_table(res, g, name, &t, err, sizeof err) != GD_OK)
            continue;
        PyObject *v = table_dict(&t);
        if (!v || PyDict_SetItemString(d, name, v) < 0)
            Py_CLEAR(d);
        Py_XDECREF(v);
    }
    return d;
}

/* The cells of gait g as summary.csv writes them, into texts; its numbers into v. */
static PyObject *row_list(const gd_results *res, int g, double *v)
{
    int nc = gd_results_n_columns(res);
    PyObject *row = PyList_New(nc);
    for (int c = 0; row && c < nc; c++) {
        PyObject *s = PyUnicode_FromString(gd_results_text(res, g, c));
        if (!s)
            Py_CLEAR(row);
        else
            PyList_SET_ITEM(row, c, s);
        v[c] = gd_results_number(res, g, c);
    }
    return row;
}

/* Per gait: its cells, whether it ran, its tables and its controller header. Returns 0, or
 * -1 with the error set. */
static int gaits_lists(const gd_results *res, double *v, PyObject *texts, PyObject *ran,
                       PyObject *tables, PyObject *ctl)
{
    int nc = gd_results_n_columns(res);
    for (int g = 0; g < gd_results_n_gaits(res); g++) {
        PyObject *row = row_list(res, g, v + (size_t)g * nc);
        PyObject *t = row ? gait_tables(res, g) : NULL;
        const char *h = gd_results_controller(res, g);
        PyObject *c = !t ? NULL : h ? PyUnicode_FromString(h) : Py_NewRef(Py_None);
        if (!row || !t || !c) {
            Py_XDECREF(row);
            Py_XDECREF(t);
            return -1;
        }
        PyList_SET_ITEM(texts, g, row);
        PyList_SET_ITEM(ran, g, PyBool_FromLong(gd_results_ran(res, g)));
        PyList_SET_ITEM(tables, g, t);
        PyList_SET_ITEM(ctl, g, c);
    }
    return 0;
}

/* Whether each column holds numbers, as bools. */
static PyObject *number_flags(const gd_results *res, int nc)
{
    PyObject *v = PyList_New(nc);
    for (int c = 0; v && c < nc; c++)
        PyList_SET_ITEM(v, c, PyBool_FromLong(gd_results_column_is_number(res, c)));
    return v;
}

/* (columns, units, is_number, texts, numbers, ran, tables, controllers) of the results. */
static PyObject *results_tuple(const gd_results *res)
{
    int n = gd_results_n_gaits(res), nc = gd_results_n_columns(res);
    PyObject *cols = str_list(res, nc, gd_results_column_name);
    PyObject *units = str_list(res, nc, gd_results_column_unit);
    PyObject *isnum = number_flags(res, nc);
    PyObject *texts = PyList_New(n), *ran = PyList_New(n), *tables = PyList_New(n);
    PyObject *ctl = PyList_New(n);
    npy_intp dims[2] = {n, nc};
    PyObject *nums = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
    if (cols && units && isnum && texts && ran && tables && ctl && nums &&
        gaits_lists(res, PyArray_DATA((PyArrayObject *)nums), texts, ran, tables, ctl) == 0)
        return Py_BuildValue("(NNNNNNNN)", cols, units, isnum, texts, nums, ran, tables, ctl);
    Py_XDECREF(cols);
    Py_XDECREF(units);
    Py_XDECREF(isnum);
    Py_XDECREF(texts);
    Py_XDECREF(ran);
    Py_XDECREF(tables);
    Py_XDECREF(ctl);
    Py_XDECREF(nums);
    return NULL;
}

/* The config: kind "file" (text is its path), "text" (YAML of len bytes) or "builtin". */
static int load(job *j, const char *kind, const char *text, Py_ssize_t len, const char *source)
{
    PyThreadState *ts = PyEval_SaveThread();
    int st = strcmp(kind, "file") == 0 ? gd_config_from_file(text, &j->cfg, j->err, sizeof j->err)
             : strcmp(kind, "text") == 0
                 ? gd_config_from_text(text, (size_t)len, source, &j->cfg, j->err, sizeof j->err)
                 : gd_config_builtin(&j->cfg, j->err, sizeof j->err);
    PyEval_RestoreThread(ts);
    if (st != GD_OK)
        PyErr_SetString(st == GD_EINPUT   ? ConfigError
                        : st == GD_ENOMEM ? PyExc_MemoryError
                                          : SolveError,
                        j->err);
    return st;
}

/* _run(kind, text, source, out, jobs, analyze): the results tuple, or ConfigError /
 * SolveError with the command line's message. */
static PyObject *py_run(PyObject *self, PyObject *args)
{
    (void)self;
    const char *kind, *text, *source, *out;
    Py_ssize_t len;
    int jobs, analyze;
    if (!PyArg_ParseTuple(args, "ss#szip", &kind, &text, &len, &source, &out, &jobs, &analyze))
        return NULL;
    job *j = PyMem_Calloc(1, sizeof *j);
    if (!j)
        return PyErr_NoMemory();
    pthread_mutex_init(&j->lock, NULL);
    pthread_cond_init(&j->cond, NULL);
    PyObject *ret = NULL;
    if (load(j, kind, text, len, source) != GD_OK)
        goto done;
    gd_run_options_init(&j->o);
    if (jobs > 0)
        j->o.jobs = jobs;
    j->o.out = out;
    j->analyze = analyze;
    if (job_run(j) == 0) {
        if (j->code == GD_OK || j->code == GD_FAILED)
            ret = results_tuple(j->res);
        else
            PyErr_SetString(j->code == GD_EINPUT   ? ConfigError
                            : j->code == GD_ENOMEM ? PyExc_MemoryError
                                                   : SolveError,
                            j->err);
    }
done:
    gd_results_free(j->res);
    gd_config_free(j->cfg);
    pthread_mutex_destroy(&j->lock);
    pthread_cond_destroy(&j->cond);
    PyMem_Free(j);
    return ret;
}

static PyMethodDef methods[] = {
    {"_run", py_run, METH_VARARGS, "_run(kind, text, source, out, jobs, analyze): the raw results"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {.m_base = PyModuleDef_HEAD_INIT,
                                    .m_name = "_gaitdesign",
                                    .m_doc = "gaitdesign's native part (libgaitdesign)",
                                    .m_size = -1,
                                    .m_methods = methods};

PyMODINIT_FUNC PyInit__gaitdesign(void)
{
    import_array();
    PyObject *m = PyModule_Create(&module);
    if (!m)
        return NULL;
    ConfigError = PyErr_NewException("gaitdesign.ConfigError", PyExc_ValueError, NULL);
    SolveError = PyErr_NewException("gaitdesign.SolveError", PyExc_RuntimeError, NULL);
    if (!ConfigError || !SolveError || PyModule_AddObjectRef(m, "ConfigError", ConfigError) < 0 ||
        PyModule_AddObjectRef(m, "SolveError", SolveError) < 0 ||
        PyModule_AddStringConstant(m, "version", gd_version()) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
