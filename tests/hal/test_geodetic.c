/*
 * hal/geodetic.h against the published series for the length of a degree on the WGS84
 * ellipsoid (as in the US NGA's and the usual geodesy tables):
 *   latitude:  111132.954 - 559.822 cos 2 lat + 1.175 cos 4 lat  m per degree
 *   longitude: 111412.84 cos lat - 93.5 cos 3 lat + 0.118 cos 5 lat  m per degree
 * at 0, 30, 45, 60 and 80 deg; the range checks; the longitude's wrap at the antimeridian.
 */
#include <math.h>

#include "hal/geodetic.h"
#include "qs_test.h"

/* Metres per degree of latitude and longitude at lat_deg, from a 1 m step. */
static void per_degree(double lat_deg, double *m_lat, double *m_lon)
{
    hal_geo_home h;
    QS_CHECK_INT(hal_geo_home_init(&h, lat_deg, 10.0, 0.0), QS_OK);
    double lat, lon, alt;
    hal_geo_from_local(&h, 1000.0, 0.0, 0.0, &lat, &lon, &alt);
    *m_lat = 1000.0 / (lat - lat_deg);
    QS_CHECK(lon == 10.0 && alt == 0.0);
    hal_geo_from_local(&h, 0.0, 1000.0, 0.0, &lat, &lon, &alt);
    *m_lon = 1000.0 / (lon - 10.0);
    QS_CHECK(lat == lat_deg);
}

static void test_lengths(void)
{
    /* The series are truncated at a few decimetres per degree (1e-5 relative). */
    const double lats[] = { 0.0, 30.0, 45.0, 60.0, 80.0 }, d = 3.14159265358979323846 / 180.0;
    for (int i = 0; i < 5; i++) {
        const double f = lats[i] * d;
        double m_lat, m_lon;
        per_degree(lats[i], &m_lat, &m_lon);
        QS_CHECK_NEAR(m_lat, 111132.954 - 559.822 * cos(2 * f) + 1.175 * cos(4 * f), 0.05);
        QS_CHECK_NEAR(m_lon, 111412.84 * cos(f) - 93.5 * cos(3 * f) + 0.118 * cos(5 * f), 0.5);
    }
}

static void test_home(void)
{
    hal_geo_home h;
    double lat, lon, alt;
    /* Altitude adds to both radii and to alt. */
    QS_CHECK_INT(hal_geo_home_init(&h, 47.397742, 8.545594, 488.0), QS_OK);
    hal_geo_from_local(&h, 0, 0, 2.5, &lat, &lon, &alt);
    QS_CHECK(lat == 47.397742 && lon == 8.545594 && alt == 490.5);
    hal_geo_home h0;
    QS_CHECK_INT(hal_geo_home_init(&h0, 47.397742, 8.545594, 0.0), QS_OK);
    QS_CHECK_REL(h0.m_to_lat_deg / h.m_to_lat_deg, 1.0 + 488.0 / 6367000.0, 2e-7);
    /* West of the antimeridian wraps. */
    QS_CHECK_INT(hal_geo_home_init(&h, 0.0, 179.9999, 0.0), QS_OK);
    hal_geo_from_local(&h, 0, 100.0, 0, &lat, &lon, &alt);
    QS_CHECK(lon < -179.999 && lon > -180.0);
    QS_CHECK_INT(hal_geo_home_init(&h, 0.0, -180.0, 0.0), QS_OK);
    hal_geo_from_local(&h, 0, -1.0, 0, &lat, &lon, &alt);
    QS_CHECK(lon > 179.9999 && lon < 180.0);
    /* Out of range, not finite, NULL. */
    QS_CHECK_INT(hal_geo_home_init(&h, 85.5, 0, 0), QS_ERR_RANGE);
    QS_CHECK_INT(hal_geo_home_init(&h, 0, 180.5, 0), QS_ERR_RANGE);
    QS_CHECK_INT(hal_geo_home_init(&h, 0, 0, 10001), QS_ERR_RANGE);
    QS_CHECK_INT(hal_geo_home_init(&h, 0, 0, -501), QS_ERR_RANGE);
    QS_CHECK_INT(hal_geo_home_init(&h, NAN, 0, 0), QS_ERR_ARG);
    QS_CHECK_INT(hal_geo_home_init(&h, 0, INFINITY, 0), QS_ERR_ARG);
    QS_CHECK_INT(hal_geo_home_init(NULL, 0, 0, 0), QS_ERR_ARG);
}

int main(void)
{
    test_lengths();
    test_home();
    return qs_test_finish("test_geodetic");
}
