/*
 * Local tangent plane <-> geodetic coordinates about a home point, for the bridges that
 * report a GPS position (PX4's HIL_GPS): latitude and longitude grow with north and east
 * over the WGS84 ellipsoid's radii of curvature at home,
 *
 *   M = a (1 - e^2) / (1 - e^2 sin^2 lat0)^(3/2)      (meridian)
 *   N = a / (1 - e^2 sin^2 lat0)^(1/2)                (prime vertical)
 *   lat = lat0 + north / (M + alt0),  lon = lon0 + east / ((N + alt0) cos lat0),
 *   alt = alt0 + up
 *
 * (a = 6378137 m, f = 1 / 298.257223563, e^2 = f (2 - f)). A flat map about home: over
 * 1 km its error against the exact geodesic is below 1 mm in latitude and 0.2 m in
 * longitude at 60 deg, far inside a GPS's noise; the flights it serves stay within that.
 */
#ifndef HAL_GEODETIC_H
#define HAL_GEODETIC_H

#include "qs/error.h"

typedef struct hal_geo_home {
    double lat_deg, lon_deg, alt_m;
    double m_to_lat_deg; /* 180 / (pi (M + alt0)) */
    double m_to_lon_deg; /* 180 / (pi (N + alt0) cos lat0) */
} hal_geo_home;

/* Home at lat_deg (|lat| <= 85), lon_deg (|lon| <= 180), alt_m (-500..10000 m above the
   ellipsoid): QS_OK, QS_ERR_ARG (NULL or not finite) or QS_ERR_RANGE. */
qs_err hal_geo_home_init(hal_geo_home *h, double lat_deg, double lon_deg, double alt_m);

/* The point north_m, east_m, up_m from home; the longitude wrapped into [-180, 180). */
void hal_geo_from_local(const hal_geo_home *h, double north_m, double east_m, double up_m,
                        double *lat_deg, double *lon_deg, double *alt_m);

#endif /* HAL_GEODETIC_H */
