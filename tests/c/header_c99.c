/* ehs.h compiles standalone as C99 with -Wall -Wextra -pedantic -Werror (this file is the
 * test: the build fails if it does not). Every type and function is named once. */
#include "ehs/c/ehs.h"

typedef ehs_status (*update_fn)(ehs_controller*, const ehs_measurement*, const ehs_reference_sample*, double, double*,
                                ehs_signals*);

int ehs_header_c99_check(void);
int ehs_header_c99_check(void) {
  update_fn f = ehs_controller_update;
  ehs_measurement m = {0.0, 0.0, 0.0};
  ehs_reference_sample r = {0.0, 0.0, 0.0, 0.0};
  ehs_signals s;
  s.fault = 0;
  (void)m;
  (void)r;
  return f != 0 && s.fault == 0 && EHS_VERSION_MAJOR >= 0 ? EHS_OK : EHS_INVALID_ARGUMENT;
}
