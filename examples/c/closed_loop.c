/* The paper's study (Section V) in C, through the C API of ehsctl (libehs):
 * the controller of a scenario, its plant and its reference, in the sampled-data loop that
 * `ehsctl run --mode sampled` runs. At each t_k = k T_s the controller reads the plant's
 * measurement and the reference, returns u_k, and the plant is integrated over
 * [t_k, t_k + T_s) with u_k held.
 *
 *   closed_loop [SCENARIO.toml [OUT.csv]]
 *
 * Without a scenario: the paper's built-in one. Writes one row every millisecond with the
 * columns of ehsctl's timeseries.csv, and prints the maximum error over [22, 23] s.
 * C99; builds with -std=c99 -Wall -Wextra -pedantic -Werror. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "ehs/c/ehs.h"

static int refused(const char* what, ehs_error* error) {
  fprintf(stderr, "closed_loop: the scenario's %s was refused:\n%s", what, ehs_error_text(error));
  ehs_error_free(error);
  return 2;
}

int main(int argc, char** argv) {
  const char* scenario = argc > 1 && argv[1][0] != '\0' ? argv[1] : NULL;
  const char* out_path = argc > 2 ? argv[2] : "closed_loop.csv";
  ehs_error* error = NULL;
  ehs_controller* controller = NULL;
  ehs_plant* plant = NULL;
  ehs_trajectory* reference = NULL;
  FILE* out = NULL;
  int status = 1;
  double t_s = 0.0, max_error_m = 0.0;
  long k = 0, n = 0, stride = 1;
  double sample_time_s = 0.0;

  controller = scenario ? ehs_controller_create_from_file(scenario, &error) : ehs_controller_create("", &error);
  if (controller == NULL) return refused("controller", error);
  plant = scenario ? ehs_plant_create_from_file(scenario, &error) : ehs_plant_create("", &error);
  if (plant == NULL) {
    ehs_controller_free(controller);
    return refused("plant", error);
  }
  reference = scenario ? ehs_trajectory_create_from_file(scenario, &error) : ehs_trajectory_create("", &error);
  if (reference == NULL) {
    ehs_plant_free(plant);
    ehs_controller_free(controller);
    return refused("reference", error);
  }
  out = fopen(out_path, "w");
  if (out == NULL) {
    fprintf(stderr, "closed_loop: cannot write %s\n", out_path);
    goto done;
  }

  sample_time_s = ehs_controller_sample_time(controller);
  n = lround(ehs_trajectory_duration(reference) / sample_time_s);
  stride = lround(1e-3 / sample_time_s);
  if (stride < 1) stride = 1;
  fprintf(out, "t,y,y_d,e,u,u_sat,p_L,p_Ld,z,r,w_hat,y_dot,sigma,delta_hat,theta_z0\n");
  printf("closed_loop: libehs %s, %s controller, T_s = %g s, %ld samples\n", ehs_version(),
         ehs_controller_type(controller), sample_time_s, n);

  for (k = 0;; ++k) {
    ehs_measurement y;
    ehs_reference_sample r;
    ehs_signals s;
    double u_m = 0.0;
    t_s = (double)k * sample_time_s;
    ehs_plant_measure(plant, &y);
    ehs_trajectory_sample(reference, t_s, &r);
    if (ehs_controller_update(controller, &y, &r, sample_time_s, &u_m, &s) != EHS_OK) {
      fprintf(stderr, "closed_loop: at t = %g s the controller held u (non-finite input)\n", t_s);
    }
    if (t_s >= 22.0 && t_s <= 23.0 && fabs(s.e_m) > max_error_m) max_error_m = fabs(s.e_m);
    if (k % stride == 0) {
      fprintf(out, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t_s,
              y.y_m, r.y_d_m, r.y_d_m - y.y_m, u_m, ehs_plant_saturate(plant, u_m), y.p_L_pa, s.p_Ld_pa, s.z_pa,
              s.r_m_s, s.w_hat, y.y_dot_m_s, s.sigma, s.delta_hat, s.theta_z0);
    }
    if (k == n) break;
    if (ehs_plant_step(plant, u_m, sample_time_s) != EHS_OK) {
      fprintf(stderr, "closed_loop: the plant diverged at t = %g s\n", t_s);
      goto done;
    }
  }
  printf("closed_loop: max |e| over [22, 23] s = %.4f mm (at the samples); wrote %s\n", max_error_m * 1e3, out_path);
  status = 0;

done:
  if (out != NULL && fclose(out) != 0) status = 1;
  ehs_trajectory_free(reference);
  ehs_plant_free(plant);
  ehs_controller_free(controller);
  return status;
}
