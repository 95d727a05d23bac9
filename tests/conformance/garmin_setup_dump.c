/* Prints the default Garmin set-up sentences (drivers/oa_garmin) for garmin_pynmea2.py. */
#include <stdio.h>

#include "oa_garmin.h"

int main(void)
{
    char buf[256];
    size_t len = 0;
    oa_garmin_config_t cfg;
    oa_garmin_default_config(&cfg);
    cfg.enable_rmc = true;
    cfg.enable_pgrme = true;
    if (oa_garmin_setup(&cfg, buf, sizeof buf, &len) != OA_OK) {
        fprintf(stderr, "oa_garmin_setup failed (need %zu bytes)\n", len);
        return 1;
    }
    fwrite(buf, 1, len, stdout);
    return 0;
}
