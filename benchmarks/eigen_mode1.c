/* The eigen vector method, mode 1, one case at a time: the per-case math of
 * solver.eigen.kernel written as plain C, for benchmarks/compiled_c.py.
 *
 * Eq 1 (SMNB of each reading, multiplied out as solver.gimbals.smnb_from_trig does),
 * eqs 2-7 (R = SMNB_a^T SMNB_b, RV = Unit[S32, S13, S21]), eqs 8-11 (the two-vector
 * frames), eq 12 (A = N^T M), eqs 13-16 with ARCTRIG (the torquing angles), eq 17 (phi
 * from the trace) and eq 18 (theta); the refusal tests of the sines (sin phi, sin theta,
 * cos theta_Z below 1e-3).  Not here: the CSM/LM consistency warnings, the gimbal-lock
 * warning, input checks.  Angles in radians; the library's sin and cos (glibc's libm).
 */
#include <math.h>

static double arctrig(double s, double c)
{
    /* FUNCTION ARCTRIG [S, C] of the 1969 note: ARCOS where |S| >= 0.7072, else ARSIN
     * moved to the far side when C < 0.  SIGN(1, S) is +1 for S = 0. */
    double sign = s >= 0.0 ? 1.0 : -1.0;
    if (fabs(s) >= 0.7072)
        return sign * acos(c > 1.0 ? 1.0 : c < -1.0 ? -1.0 : c);
    double r = asin(s);
    return c < 0.0 ? sign * M_PI - r : r;
}

static void smnb(const double *g, double m[3][3])
{
    double si = sin(g[0]), ci = cos(g[0]);
    double sm = sin(g[1]), cm = cos(g[1]);
    double so = sin(g[2]), co = cos(g[2]);
    double smci = sm * ci, smsi = sm * si;
    m[0][0] = cm * ci;
    m[0][1] = sm;
    m[0][2] = -(cm * si);
    m[1][0] = so * si - co * smci;
    m[1][1] = co * cm;
    m[1][2] = co * smsi + so * ci;
    m[2][0] = so * smci + co * si;
    m[2][1] = -(so * cm);
    m[2][2] = co * ci - so * smsi;
}

/* Eqs 2-4 and 17: the unit axis of R = a^T b, sin phi and cos phi. */
static void eigen_axis(double a[3][3], double b[3][3], double rv[3], double *sin_phi,
                       double *cos_phi)
{
    double r[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r[i][j] = a[0][i] * b[0][j] + a[1][i] * b[1][j] + a[2][i] * b[2][j];
    double v0 = r[1][2] - r[2][1], v1 = r[2][0] - r[0][2], v2 = r[0][1] - r[1][0];
    double norm = sqrt(v0 * v0 + v1 * v1 + v2 * v2);
    double inv = 1.0 / (norm > 1e-150 ? norm : 1e-150);
    rv[0] = v0 * inv;
    rv[1] = v1 * inv;
    rv[2] = v2 * inv;
    *sin_phi = 0.5 * norm;
    double c = 0.5 * (r[0][0] + r[1][1] + r[2][2] - 1.0);
    *cos_phi = c > 1.0 ? 1.0 : c < -1.0 ? -1.0 : c;
}

/* Eqs 8-11: rows UX, UY, UZ of the frame of unit vectors v1, v2; returns |v1 x v2|. */
static double frame(const double v1[3], const double v2[3], double f[3][3])
{
    double x0 = v1[1] * v2[2] - v1[2] * v2[1];
    double x1 = v1[2] * v2[0] - v1[0] * v2[2];
    double x2 = v1[0] * v2[1] - v1[1] * v2[0];
    double norm = sqrt(x0 * x0 + x1 * x1 + x2 * x2);
    double inv = 1.0 / (norm > 1e-150 ? norm : 1e-150);
    for (int i = 0; i < 3; i++)
        f[0][i] = v1[i];
    f[1][0] = x0 * inv;
    f[1][1] = x1 * inv;
    f[1][2] = x2 * inv;
    f[2][0] = f[0][1] * f[1][2] - f[0][2] * f[1][1];
    f[2][1] = f[0][2] * f[1][0] - f[0][0] * f[1][2];
    f[2][2] = f[0][0] * f[1][1] - f[0][1] * f[1][0];
    return norm;
}

/* n cases; csm and lm batch-first (n, 3 attitudes, 3 angles); out (n, 4): the torquing
 * angles (x, y, z) and theta; phi (n, 2); returns the number of refused cases. */
long solve_mode1(long n, const double *csm, const double *lm, double *out, double *phi)
{
    long refused = 0;
    for (long i = 0; i < n; i++) {
        double s[2][3][3][3], rv1[2][3], rv2[2][3], f[2][3][3];
        double sin1[2], cos1[2], sin2[2], cos2[2], sin_t[2];
        const double *g[2] = {csm + 9 * i, lm + 9 * i};
        for (int v = 0; v < 2; v++) {
            for (int k = 0; k < 3; k++)
                smnb(g[v] + 3 * k, s[v][k]);
            eigen_axis(s[v][0], s[v][1], rv1[v], &sin1[v], &cos1[v]);
            eigen_axis(s[v][1], s[v][2], rv2[v], &sin2[v], &cos2[v]);
            sin_t[v] = frame(rv1[v], rv2[v], f[v]);
        }
        double a[3][3];
        for (int p = 0; p < 3; p++)
            for (int q = 0; q < 3; q++)
                a[p][q] = f[0][0][p] * f[1][0][q] + f[0][1][p] * f[1][1][q] +
                          f[0][2][p] * f[1][2][q];
        /* Eqs 13-16. */
        double cos_z = sqrt(a[0][2] * a[0][2] + a[0][0] * a[0][0]);
        double inv = 1.0 / (cos_z > 1e-300 ? cos_z : 1e-300);
        double zd1 = -a[0][2] * inv, zd3 = a[0][0] * inv + (cos_z == 0.0);
        double y = arctrig(zd1, zd3);
        double z = arctrig(a[0][1], zd3 * a[0][0] - zd1 * a[0][2]);
        double x = arctrig(zd1 * a[1][0] + zd3 * a[1][2], zd1 * a[2][0] + zd3 * a[2][2]);
        double ct = rv1[0][0] * rv2[0][0] + rv1[0][1] * rv2[0][1] + rv1[0][2] * rv2[0][2];
        ct = ct > 1.0 ? 1.0 : ct < -1.0 ? -1.0 : ct;
        double *o = out + 4 * i;
        o[0] = x;
        o[1] = y;
        o[2] = z;
        o[3] = acos(ct);
        phi[2 * i] = acos(cos1[0]);
        phi[2 * i + 1] = acos(cos2[0]);
        double worst = fmin(fmin(fmin(sin1[0], sin1[1]), fmin(sin2[0], sin2[1])),
                            fmin(fmin(sin_t[0], sin_t[1]), cos_z));
        refused += worst < 1e-3;
    }
    return refused;
}
