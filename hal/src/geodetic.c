#include "hal/geodetic.h"

#include <math.h>
#include <stddef.h>

#define WGS84_A_M 6378137.0
#define WGS84_F (1.0 / 298.257223563)
#define PI 3.14159265358979323846

qs_err hal_geo_home_init(hal_geo_home *h, double lat_deg, double lon_deg, double alt_m)
{
    if (h == NULL || !isfinite(lat_deg) || !isfinite(lon_deg) || !isfinite(alt_m))
        return QS_ERR_ARG;
    if (!(fabs(lat_deg) <= 85.0) || !(fabs(lon_deg) <= 180.0) || !(alt_m >= -500.0) ||
        !(alt_m <= 10000.0))
        return QS_ERR_RANGE;
    const double e2 = WGS84_F * (2.0 - WGS84_F);
    const double lat = lat_deg * (PI / 180.0), s = sin(lat);
    const double w = 1.0 - e2 * s * s;
    const double m = WGS84_A_M * (1.0 - e2) / (w * sqrt(w)), n = WGS84_A_M / sqrt(w);
    h->lat_deg = lat_deg;
    h->lon_deg = lon_deg;
    h->alt_m = alt_m;
    h->m_to_lat_deg = 180.0 / (PI * (m + alt_m));
    h->m_to_lon_deg = 180.0 / (PI * (n + alt_m) * cos(lat));
    return QS_OK;
}

void hal_geo_from_local(const hal_geo_home *h, double north_m, double east_m, double up_m,
                        double *lat_deg, double *lon_deg, double *alt_m)
{
    *lat_deg = h->lat_deg + north_m * h->m_to_lat_deg;
    double lon = h->lon_deg + east_m * h->m_to_lon_deg;
    if (lon >= 180.0)
        lon -= 360.0;
    else if (lon < -180.0)
        lon += 360.0;
    *lon_deg = lon;
    *alt_m = h->alt_m + up_m;
}
