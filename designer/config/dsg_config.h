/* Gait-library configuration (SPEC 7): YAML through libcyaml, validated, with every error
 * naming the file, the line and the key.
 *
 * The loader is in parts (dsg_config_impl.h): schema, line index, validation, expansion.
 * A new library-wide key is a raw_* field plus a schema entry (dsg_config_schema.c) and its
 * check (dsg_config_check.c); a new sweepable gait key is one entry in dsg_cfg_sweep_keys
 * (dsg_config_keys.c) and its slot in dsg_cfg_values. */
#ifndef DSG_CONFIG_H
#define DSG_CONFIG_H

#include <stddef.h>
#include <stdio.h>

#include "dyn_actuation.h"
#include "dyn_contact.h"
#include "dyn_model.h"
#include "dyn_sim.h"
#include "ocp_solve.h"

enum { DSG_NAME_MAX = 128, DSG_MAX_SMOOTHING = 8, DSG_SWEPT_MAX = 16 };

/* Co-design of a gait (SPEC 9.1): the demanded period and the robot parameters the optimiser
 * chooses; `shared` when they come from the library's design (solved before the gaits). */
typedef struct {
    int active;
    int shared;
    double period; /* s, demanded */
    int n_free;
    ocp_free free[OCP_N_KEYS];
    double leg_stiffness, hip_stiffness; /* N m/rad, the gait's robot before the design */
    double value[OCP_N_KEYS];            /* shared: the designed values (per free entry) */
    int at_bound[OCP_N_KEYS];            /* shared: which ended on a bound */
    double effort_config;                /* shared: N m, the gait on its config robot */
} dsg_design;

/* One gait after sweep expansion and contact resolution. */
typedef struct {
    char name[DSG_NAME_MAX];
    dyn_contact contact;
    dyn_model model;          /* the gait's robot: the library's, or its own (SPEC 9.6) */
    double walking_gamma;     /* N/m, the walking contact's stiffness when gamma is not given */
    double u_max;             /* N m, torque box of the optimiser: actuation.u_max, else 500 */
    dyn_actuation actuation;  /* SPEC 10.1: the library's, type and u_max as the gait gives */
    double leg_mass, gravity; /* kg, m/s^2: the gait's robot's (for the cost of transport) */
    int max_iter;             /* Ipopt iterations per continuation stage */
    char match[DSG_NAME_MAX]; /* walking gait whose area a jogging gait matches, or "" */
    int entry;                /* index of its entry under gaits: in the config */
    int name_line;            /* line of that entry's name in the config (for messages) */
    char base[DSG_NAME_MAX];  /* that entry's name (the gait's name without sweep suffix) */
    int sweep_index;          /* position in that entry's sweep (0 when not swept) */
    int sweep_total;          /* gaits the entry expands to (1 when not swept) */
    char sweep_key[16];       /* the fastest-varying swept key, "" when not swept */
    double sweep_value;       /* its value for this gait */
    int n_swept;              /* every swept key, slowest-varying first (the last: sweep_key) */
    char swept_key[DSG_SWEPT_MAX][16];
    double swept_value[DSG_SWEPT_MAX];
    dsg_design design; /* co-design; design.active 0 without */
} dsg_gait;

/* Gains of the entrainment controller (SPEC 5.2); NaN: the controller's default. */
typedef struct {
    double kp;       /* N m/rad */
    double kd;       /* N m s/rad */
    double k_phase;  /* 1/s */
    double k_freq;   /* 1/s^2 */
    double k_effort; /* share of the effort's Gauss-Newton frequency step per cycle */
    /* Sampled control (SPEC 10.3): the controller as a robot runs it; rate 0: continuous. */
    double rate;           /* Hz */
    double delay;          /* s */
    double noise_angle;    /* rad, standard deviation */
    double noise_velocity; /* rad/s, standard deviation */
    double quantum;        /* rad */
    int seed;
} dsg_control;

/* The band of the resonance curve (SPEC 9.2): fractions of omega_opt; 0 points: off. */
typedef struct {
    double from, to;
    int points;
} dsg_resonance_band;

enum { DSG_SHARED_MAX = 32 };

/* A library-level design (SPEC 9.1): free model keys shared by several gaits. */
typedef struct {
    int n_gaits; /* 0: none */
    int gait[DSG_SHARED_MAX];
    double period[DSG_SHARED_MAX]; /* s, demanded */
    double weight[DSG_SHARED_MAX];
    int n_free;
    ocp_free free[OCP_N_KEYS];
} dsg_shared_design;

typedef struct {
    char source[512]; /* file name for messages, "<built-in paper.yaml>" */
    char library[DSG_NAME_MAX];
    dyn_model model;       /* the library's robot; a gait may have its own (dsg_gait.model) */
    dyn_physical physical; /* its physical parameters (nominal where J, K, G are given) */
    int model_matrices;    /* 1: the model was given as J, K, G */
    double walking_gamma;  /* N/m */
    ocp_options ocp;       /* defaults of the optimiser (per-gait u_max, max_iter aside) */
    dsg_control control;
    dyn_actuation actuation; /* actuation: (SPEC 10.1), a gait may change type and u_max */
    dsg_resonance_band resonance;
    int animation_cycles; /* animation.cycles: of the optimal gait per animation, 0: none */
    int floquet; /* 1: the Floquet multipliers of every gait (SPEC 9.3; analysis.floquet) */
    int margins; /* 1: the controller's loop-rate and delay margins (SPEC 10.3) */
    const dyn_sim_integrator *sim_integrator; /* sim.integrator (NULL: the default) */
    double sim_rtol; /* sim.rtol, relative tolerance of every simulation (0: their defaults) */
    dsg_gait *gaits;
    int n_gaits;
    char *text; /* the config exactly as read (NUL-terminated), for DIR/config.yaml */
    size_t text_len;
    const volatile sig_atomic_t *stop; /* the run's stop flag (set by main, not the file) */
    FILE *progress;                    /* a long solve says so here (set by main; NULL: quiet) */
    double progress_ms;                /* every so many ms of one solve (main: 5000) */
    dsg_shared_design shared_design;
} dsg_config;

/* Loads and validates a config file. Returns 0, or -1 with "FILE:LINE: key: reason" in err. */
int dsg_config_load_file(const char *path, dsg_config *cfg, char *err, size_t errlen);

/* The same, saying on progress (NULL: nothing) how far the expansion of a large library
 * has come: a line every DSG_CONFIG_PROGRESS_STEP gaits. */
int dsg_config_load_file_progress(const char *path, FILE *progress, dsg_config *cfg, char *err,
                                  size_t errlen);
#define DSG_CONFIG_PROGRESS_STEP 10000

/* Same from a string in memory (the built-in library); `source` names it in messages. */
int dsg_config_load_data(const char *yaml, size_t len, const char *source, dsg_config *cfg,
                         char *err, size_t errlen);

/* The unit of a sweepable key as an axis writes it ("N", "rad"; "" for none). */
const char *dsg_config_key_unit(const char *key);

/* Releases what a successful load allocated. */
void dsg_config_free(dsg_config *cfg);

/* The built-in copy of configs/paper.yaml. */
extern const char dsg_builtin_paper_yaml[];
extern const size_t dsg_builtin_paper_yaml_len;

#endif
