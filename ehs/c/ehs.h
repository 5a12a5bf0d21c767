/* ehs.h: the C API of ehsctl (libehs). C99; usable from C, C++, Python ctypes, MATLAB's
 * loadlibrary, Rust and any language with a C foreign-function interface.
 *
 * Three kinds of object, each created from a scenario (the TOML text `ehsctl check` accepts,
 * or a file of it; "" is the paper's built-in scenario):
 *   ehs_controller  the scenario's controller (controller.type: every law of
 *                   `ehsctl controllers`), the same update() that `ehsctl run --mode sampled`
 *                   calls at every sample;
 *   ehs_plant       the scenario's actuator, eqs. (1)-(10), stepped by h with a held spool
 *                   command, integrated as sampled mode does (RK4 sub-steps of simulation.dt_s);
 *   ehs_trajectory  the scenario's reference y_d(t) and its first three derivatives.
 *
 * Units are SI throughout (m, m/s, Pa, s); every field name ends in its unit.
 *
 * Errors. No function prints, aborts or lets a C++ exception out. A create function returns
 * NULL when the scenario is refused and, when `error` is not NULL, sets *error to an ehs_error
 * that lists every problem (one per key, as `ehsctl check` words it); free it with
 * ehs_error_free(). Other functions return an ehs_status. Every call that refuses an argument
 * or fails (a status other than EHS_OK, or NULL, NaN or 0 from a function that returns a
 * value) leaves a message in ehs_last_error(): the function, the argument, its value and what
 * is allowed.
 *
 * Handles. A handle is a value of the library's table of live objects, not an address: every
 * function looks its handle up before it uses it, so NULL, a handle already freed (a second
 * free included), a handle of another kind (a plant passed as a controller) and a value the
 * library never returned are refused (EHS_INVALID_ARGUMENT, or NULL/NaN/0, and a message;
 * a free function does nothing), and none of these reads freed memory. What stays undefined:
 * a handle used in one thread while another thread frees it; a pointer argument other than a
 * handle (measurement, u_m, x, ...) that is neither NULL nor valid memory of its type; and a
 * handle reused after 2^36 (2^12 on 32-bit platforms) later creates of the same slot.
 *
 * Real time. ehs_controller_update(), ehs_controller_output(), ehs_plant_step() and
 * ehs_trajectory_sample() allocate nothing, take no lock and do no I/O; all allocation
 * happens in the create functions, which (with the free functions) take one process-wide lock
 * to register and release handles.
 *
 * Threads. Handles are independent: different handles may be used from different threads at
 * once. One handle must not be used by two threads at the same time (no function locks);
 * functions that take a `const` handle may run concurrently with each other on it.
 * ehs_version(), ehs_version_number() and ehs_last_error() may be called from any thread.
 */
#ifndef EHS_C_EHS_H
#define EHS_C_EHS_H

#include <stddef.h>

#define EHS_VERSION_MAJOR 0
#define EHS_VERSION_MINOR 1
#define EHS_VERSION_PATCH 0

#if defined(_WIN32)
#define EHS_API
#elif defined(__GNUC__)
#define EHS_API __attribute__((visibility("default")))
#else
#define EHS_API
#endif

/* In C++, the functions are noexcept: a caller can rely on it, and a test checks it. */
#if defined(__cplusplus)
#define EHS_NOEXCEPT noexcept
extern "C" {
#else
#define EHS_NOEXCEPT
#endif

/* The longest controller period ehs_controller_update() takes [s]: longer than any control
 * period of a valve loop, short enough that explicit Euler over it cannot overflow the states
 * of a law with sane gains. */
#define EHS_CONTROLLER_MAX_DT_S 1.0
/* The most RK4 sub-steps one ehs_plant_step() takes (h_s <= 1e7 * simulation.dt_s: 100 s at
 * the paper's dt of 1e-5 s), so that a step's work is bounded. */
#define EHS_PLANT_MAX_SUBSTEPS 10000000

typedef enum ehs_status {
  EHS_OK = 0,
  /* ehs_controller_update/output: a non-finite measurement, reference or result. The last
   * valid u is returned, the controller's states are not advanced, and signals.fault is 1. */
  EHS_HELD = 1,
  /* A NULL, freed or wrong-kind handle, a NULL pointer, a wrong length, a non-finite,
   * negative or too long step (EHS_CONTROLLER_MAX_DT_S, EHS_PLANT_MAX_SUBSTEPS), an index out
   * of range, or a non-finite state. Nothing was changed; ehs_last_error() says which. */
  EHS_INVALID_ARGUMENT = 2,
  /* The plant's integration left the finite numbers (a diverged loop). Its state is kept as
   * it was before the step. */
  EHS_DIVERGED = 3
} ehs_status;

/* What a position controller reads at one sample. */
typedef struct ehs_measurement {
  double y_m;       /* piston position y */
  double y_dot_m_s; /* piston velocity y' */
  double p_L_pa;    /* load pressure p_L */
} ehs_measurement;

/* The reference at one sample: y_d and its first three time derivatives. */
typedef struct ehs_reference_sample {
  double y_d_m;
  double y_d_dot_m_s;
  double y_d_ddot_m_s2;
  double y_d_dddot_m_s3;
} ehs_reference_sample;

/* The signals a controller computed at one sample, for logging. The fields are the paper's;
 * a baseline fills e and u and its own analogue of r, p_Ld and z where it has one
 * (`ehsctl controllers --details` says which), and leaves the rest at 0. */
typedef struct ehs_signals {
  double u_m;       /* commanded spool position u, before saturation */
  double e_m;       /* tracking error e = y_d - y, eq. (11) */
  double r_m_s;     /* filtered error r = e' + k_e e, eq. (12) */
  double p_Ld_pa;   /* virtual control p_Ld, eq. (18) */
  double z_pa;      /* backstepping error z = p_L - p_Ld, eq. (16) */
  double w_hat;     /* NN weight w^ the sample used, eq. (26) [m*sqrt(Pa)] */
  double delta_hat; /* NN compensation delta^ = w^ sigma(z), eq. (26) [m*sqrt(Pa)] */
  double sigma;     /* NN activation sigma(z), eq. (23) */
  double theta_z0;  /* theta_z0 used to form u, eq. (3) [sqrt(Pa)] */
  int saturation;   /* +1: u above valve.spool_upper_m; -1: below valve.spool_lower_m; 0: inside */
  int fault;        /* 1 when this sample's inputs or result were not finite (u held) */
} ehs_signals;

typedef struct ehs_error ehs_error;
typedef struct ehs_controller ehs_controller;
typedef struct ehs_plant ehs_plant;
typedef struct ehs_trajectory ehs_trajectory;

/* ---------------------------------------------------------------- version */

/* "0.1.0": the library's version, which may differ from the header's EHS_VERSION_* when a
 * program runs against a newer libehs. */
EHS_API const char* ehs_version(void) EHS_NOEXCEPT;
/* major * 10000 + minor * 100 + patch. */
EHS_API unsigned ehs_version_number(void) EHS_NOEXCEPT;

/* ---------------------------------------------------------------- errors */

/* The message of the last call in this thread that refused an argument or failed, e.g.
 * "ehs_plant_step: h_s = 1e+09: takes 1e+14 RK4 sub-steps of simulation.dt_s = 1e-05 s; at
 * most 10000000 (EHS_PLANT_MAX_SUBSTEPS)"; "" before any. A call that succeeds leaves it as it
 * was. Never NULL; valid until this thread's next call into the library. */
EHS_API const char* ehs_last_error(void) EHS_NOEXCEPT;

/* The number of problems (at least 1). */
EHS_API size_t ehs_error_count(const ehs_error* error) EHS_NOEXCEPT;
/* Problem i: "where: key = value: what is allowed", e.g.
 * "scenario.toml:4:11: plant.mass_kg = -3: must be finite and > 0". NULL when i is out of range. */
EHS_API const char* ehs_error_message(const ehs_error* error, size_t i) EHS_NOEXCEPT;
/* The scenario key problem i is about ("plant.mass_kg"), or "" for a syntax error. */
EHS_API const char* ehs_error_key(const ehs_error* error, size_t i) EHS_NOEXCEPT;
/* Every message, one per line. */
EHS_API const char* ehs_error_text(const ehs_error* error) EHS_NOEXCEPT;
EHS_API void ehs_error_free(ehs_error* error) EHS_NOEXCEPT;

/* ---------------------------------------------------------------- controller */

/* The scenario's controller, from TOML text ("" or NULL: the paper's built-in scenario). */
EHS_API ehs_controller* ehs_controller_create(const char* scenario_toml, ehs_error** error) EHS_NOEXCEPT;
/* The same from a scenario file (relative paths inside it resolve from its folder). */
EHS_API ehs_controller* ehs_controller_create_from_file(const char* path, ehs_error** error) EHS_NOEXCEPT;
EHS_API void ehs_controller_free(ehs_controller* controller) EHS_NOEXCEPT;

/* The law's name, as `ehsctl controllers` lists it ("robust_nn_backstepping", "pid", ...). */
EHS_API const char* ehs_controller_type(const ehs_controller* controller) EHS_NOEXCEPT;
/* The scenario's controller period simulation.sample_time_s [s]. */
EHS_API double ehs_controller_sample_time(const ehs_controller* controller) EHS_NOEXCEPT;
/* "" when the scenario is in simulation.mode = "sampled", the mode this controller runs in;
 * else a warning that its gains were set (or tuned) for the continuous law, which can saturate
 * nearly all the time when sampled. NULL for an invalid handle. */
EHS_API const char* ehs_controller_warning(const ehs_controller* controller) EHS_NOEXCEPT;

/* One control period: u from the measurement and the reference sample, then the controller's
 * states advanced over dt_s (explicit Euler, then the law's projection), 0 <= dt_s <=
 * EHS_CONTROLLER_MAX_DT_S. Writes u to *u_m and, when `signals` is not NULL, the sample's
 * signals. EHS_HELD: see ehs_status (advanced states that would not be finite hold u too). */
EHS_API ehs_status ehs_controller_update(ehs_controller* controller, const ehs_measurement* measurement,
                                         const ehs_reference_sample* reference, double dt_s, double* u_m,
                                         ehs_signals* signals) EHS_NOEXCEPT;
/* u and the signals at the current states, without advancing them: what update() would
 * return. For a master that reads the output before it steps (FMI co-simulation). */
EHS_API ehs_status ehs_controller_output(const ehs_controller* controller, const ehs_measurement* measurement,
                                         const ehs_reference_sample* reference, double* u_m,
                                         ehs_signals* signals) EHS_NOEXCEPT;
/* Back to the scenario's initial states (w^(0) = controller.w_hat_initial, ...), u held = 0. */
EHS_API void ehs_controller_reset(ehs_controller* controller) EHS_NOEXCEPT;

/* The law's continuous states (robust_nn_backstepping: w_hat; pid: x_I, x_f; aux_backstepping:
 * lambda; backstepping: none), for warm starts and logging. */
EHS_API size_t ehs_controller_state_count(const ehs_controller* controller) EHS_NOEXCEPT;
/* State i's name ("w_hat") and unit ("m·√Pa", UTF-8); NULL when i is out of range. */
EHS_API const char* ehs_controller_state_name(const ehs_controller* controller, size_t i) EHS_NOEXCEPT;
EHS_API const char* ehs_controller_state_unit(const ehs_controller* controller, size_t i) EHS_NOEXCEPT;
/* Copies the n = ehs_controller_state_count() states into x. */
EHS_API ehs_status ehs_controller_get_state(const ehs_controller* controller, double* x, size_t n) EHS_NOEXCEPT;
/* Sets the n states (finite), projected as update() projects them (e.g. |w^| <= w-bar). */
EHS_API ehs_status ehs_controller_set_state(ehs_controller* controller, const double* x, size_t n) EHS_NOEXCEPT;
/* How many updates held u because of non-finite inputs or results, since create or reset. */
EHS_API size_t ehs_controller_fault_count(const ehs_controller* controller) EHS_NOEXCEPT;
/* The signals the law declares of its own, beyond ehs_signals' fields (pid: pid_p, pid_i,
 * pid_d, pid_ff, the terms of its command; the paper's law and the backstepping laws: none):
 * the columns of the same names in timeseries.csv. */
EHS_API size_t ehs_controller_signal_count(const ehs_controller* controller) EHS_NOEXCEPT;
/* Signal i's name ("pid_p") and unit ("m", UTF-8); NULL when i is out of range. */
EHS_API const char* ehs_controller_signal_name(const ehs_controller* controller, size_t i) EHS_NOEXCEPT;
EHS_API const char* ehs_controller_signal_unit(const ehs_controller* controller, size_t i) EHS_NOEXCEPT;
/* Copies the n = ehs_controller_signal_count() signals of the last update (held with u when
 * it faulted; 0 before the first) into x. */
EHS_API ehs_status ehs_controller_get_signals(const ehs_controller* controller, double* x, size_t n) EHS_NOEXCEPT;

/* ---------------------------------------------------------------- plant */

/* The scenario's actuator (plant, valve and load sections) at its initial state: the paper's
 * eqs. (1)-(2), or with the rig's physics when the scenario turns it on (valve dynamics, two
 * chambers, friction, end stops, pressure limits; docs/fidelity.md). */
EHS_API ehs_plant* ehs_plant_create(const char* scenario_toml, ehs_error** error) EHS_NOEXCEPT;
EHS_API ehs_plant* ehs_plant_create_from_file(const char* path, ehs_error** error) EHS_NOEXCEPT;
EHS_API void ehs_plant_free(ehs_plant* plant) EHS_NOEXCEPT;

/* Integrates the plant from its time t to t + h_s with the spool command u_m held (sat() is
 * inside the plant, eq. (5); u_m not NaN): RK4 sub-steps of simulation.dt_s (h_s a multiple
 * of it), or of h_s / ceil(h_s / dt_s) otherwise. h_s > 0 and finite, at most
 * EHS_PLANT_MAX_SUBSTEPS sub-steps, and large enough that t + h_s > t. EHS_DIVERGED: the
 * state and the time are kept as they were. */
EHS_API ehs_status ehs_plant_step(ehs_plant* plant, double u_m, double h_s) EHS_NOEXCEPT;
/* An external force added to the scenario's load F_L(t) from the next step on (default 0). */
EHS_API ehs_status ehs_plant_set_external_force(ehs_plant* plant, double force_n) EHS_NOEXCEPT;
/* The measurement of the current state. */
EHS_API ehs_status ehs_plant_measure(const ehs_plant* plant, ehs_measurement* measurement) EHS_NOEXCEPT;
/* sat(u) [m] for a spool command u_m, eq. (5), with the scenario's spool limits. */
EHS_API double ehs_plant_saturate(const ehs_plant* plant, double u_m) EHS_NOEXCEPT;
/* The plant's time [s] (0 at create and reset). */
EHS_API double ehs_plant_time(const ehs_plant* plant) EHS_NOEXCEPT;
/* Back to the scenario's initial state at t = 0, external force 0. */
EHS_API void ehs_plant_reset(ehs_plant* plant) EHS_NOEXCEPT;
/* The state (y, y', p_L) as an ehs_measurement; set_state requires finite values. A rig plant
 * takes its chambers at rest for that p_L and its spool at 0, at rest. */
EHS_API ehs_status ehs_plant_set_state(ehs_plant* plant, const ehs_measurement* state) EHS_NOEXCEPT;
/* The plant's continuous states, as its components declare them: y, y_dot and p_L for the
 * paper's plant; for a rig, y, y_dot, its cylinder's (p_L, or p_A and p_B with two chambers)
 * and its spool's (x_v with first-order valve dynamics, x_v and x_v_dot with second-order). */
EHS_API size_t ehs_plant_state_count(const ehs_plant* plant) EHS_NOEXCEPT;
/* State i's name ("p_A") and unit ("Pa"); NULL when i is out of range. */
EHS_API const char* ehs_plant_state_name(const ehs_plant* plant, size_t i) EHS_NOEXCEPT;
EHS_API const char* ehs_plant_state_unit(const ehs_plant* plant, size_t i) EHS_NOEXCEPT;
/* Copies the n = ehs_plant_state_count() states into x, in that order. */
EHS_API ehs_status ehs_plant_get_state(const ehs_plant* plant, double* x, size_t n) EHS_NOEXCEPT;

/* ---------------------------------------------------------------- reference */

EHS_API ehs_trajectory* ehs_trajectory_create(const char* scenario_toml, ehs_error** error) EHS_NOEXCEPT;
EHS_API ehs_trajectory* ehs_trajectory_create_from_file(const char* path, ehs_error** error) EHS_NOEXCEPT;
EHS_API void ehs_trajectory_free(ehs_trajectory* trajectory) EHS_NOEXCEPT;
/* y_d(t) and its derivatives at t_s (finite; EHS_INVALID_ARGUMENT where y_d is not finite). */
EHS_API ehs_status ehs_trajectory_sample(const ehs_trajectory* trajectory, double t_s,
                                         ehs_reference_sample* sample) EHS_NOEXCEPT;
/* The scenario's horizon simulation.duration_s [s]. */
EHS_API double ehs_trajectory_duration(const ehs_trajectory* trajectory) EHS_NOEXCEPT;

#if defined(__cplusplus)
}
#endif

#endif /* EHS_C_EHS_H */
