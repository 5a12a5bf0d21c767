/* ehsctl on a microcontroller: one control law, its update at a fixed period, no heap, no
 * exceptions, no I/O.
 *
 * The law and its parameters come from a scenario, by `ehsctl export-c SCENARIO --out DIR`,
 * which validates them on the host and writes DIR/ehs_params.h (the law, the layout, and the
 * storage this law needs) and DIR/ehs_params.c (the values: `ehs_scenario_params`). Compile
 * ehs_mcu.cpp and the law's sources with DIR on the include path (docs/embedded.md).
 *
 *   static ehs_mcu_controller ctl;                       // the caller's storage
 *   if (ehs_mcu_init(&ctl, &ehs_scenario_params) != EHS_MCU_OK) { ... }
 *   // every T_s = ehs_scenario_params.simulation_sample_time_s, in the timer's interrupt:
 *   ehs_mcu_sensors s = {y_m, v_m_s, p_L_pa};
 *   ehs_mcu_reference r = {y_d_m, dy_d_m_s, ddy_d_m_s2, dddy_d_m_s3};
 *   double u_m = ehs_mcu_update(&ctl, &s, &r);         // the spool command [m]
 *
 * With `export-c --precision single` (EHS_PARAMS_SINGLE 1) the law computes in float, for a
 * single-precision FPU; the interface stays in double.
 *
 * SI units throughout. ehs_mcu_update() never returns NaN: with a non-finite input or result
 * it holds the last valid u and counts a fault (as ehsctl's sampled loop and its C API do). */
#ifndef EHS_MCU_H_
#define EHS_MCU_H_

#include <stddef.h>

#include "ehs_params.h" /* generated: EHS_PARAMS_LAW, EHS_CONTROLLER_BYTES, ehs_params */

#ifdef __cplusplus
extern "C" {
#endif

/* The law's storage, owned by the caller (a static, or on a task's stack): no heap. */
typedef struct ehs_mcu_controller {
  union {
    double align_;
    unsigned char bytes[EHS_CONTROLLER_BYTES];
  } storage;
} ehs_mcu_controller;

/* What the sensors give: y [m], dy/dt [m/s], p_L [Pa]. */
typedef struct ehs_mcu_sensors {
  double y_m;
  double v_m_s;
  double p_L_pa;
} ehs_mcu_sensors;

/* The reference sample: y_d [m] and its first three derivatives. */
typedef struct ehs_mcu_reference {
  double y_m;
  double dy_m_s;
  double ddy_m_s2;
  double dddy_m_s3;
} ehs_mcu_reference;

typedef enum ehs_mcu_status {
  EHS_MCU_OK = 0,
  EHS_MCU_NULL = 1,           /* a null pointer */
  EHS_MCU_BAD_CODE = 3,       /* a flag or choice holds no valid code (ehs_mcu_bad_param tells which) */
  EHS_MCU_BAD_PERIOD = 4      /* simulation_sample_time_s is not finite and > 0 */
} ehs_mcu_status;

/* Builds the law from `params` into `c` (overwriting whatever it held). The parameters were
 * validated by export-c, whose ehs_params.h this build was compiled with
 * (a header of another layout does not compile); init checks the codes of the flags and choices
 * and the period. */
ehs_mcu_status ehs_mcu_init(ehs_mcu_controller* c, const ehs_params* params);
/* The slot (0-based, in ehs_params' field order) that made ehs_mcu_init return
 * EHS_MCU_BAD_CODE. */
size_t ehs_mcu_bad_param(void);

/* One control period: u [m] from the sensors and the reference; then the law's states advance
 * by T_s. On storage init has not built (or a failed init), 0 and nothing else; a null s or r is
 * a fault (u held). */
double ehs_mcu_update(ehs_mcu_controller* c, const ehs_mcu_sensors* s, const ehs_mcu_reference* r);
/* Back to the initial states, u = 0, no fault. */
void ehs_mcu_reset(ehs_mcu_controller* c);
/* 1 when the last update held u (non-finite input or result), or no law is built; the count of
 * such updates. */
int ehs_mcu_fault(const ehs_mcu_controller* c);
size_t ehs_mcu_fault_count(const ehs_mcu_controller* c);

/* The law's continuous states (names and units in ehs_params.h: EHS_STATE_NAMES), as doubles
 * (a single-precision law's floats widened). */
size_t ehs_mcu_state_count(void);
void ehs_mcu_get_states(const ehs_mcu_controller* c, double* x);

/* The bytes of the law's storage this build needs: <= EHS_CONTROLLER_BYTES. */
size_t ehs_mcu_storage_bytes(void);

#ifdef __cplusplus
}
#endif

#endif /* EHS_MCU_H_ */
