/*
 * dadd_fix.c: correctly rounded double add/subtract for the soft-float double of a
 * Cortex-M4F, around libgcc's.
 *
 * libgcc 12.2's __aeabi_dadd / __aeabi_dsub (config/arm/ieee754-df.S, the Debian and Arm GNU
 * toolchain 12.2.rel1) misround when the exponents differ by exactly 33 and an effective
 * subtraction renormalizes the result one bit left: the low word of the smaller operand
 * is kept only as a sticky bit, but after the left shift its top bit is the rounding bit.
 * About half of such cases come out one ulp low (e.g. 1.0 - 0x1.dba2f599ea5edp-33); found
 * by comparing the double build with the host bit for bit. Every other case, and
 * multiply and divide, agree with IEEE 754 (300,000 random pairs, all exponent gaps).
 *
 * Linked with -Wl,--wrap=__aeabi_dadd,--wrap=__aeabi_dsub,--wrap=__aeabi_drsub: the wrappers
 * compute the faulty case here in integer arithmetic (round to nearest, ties to even) and
 * hand every other case to libgcc's fast code. Integer operations only: a double operation
 * in this file would call the wrapper again.
 */
#include <stdint.h>
#include <string.h>

#define AAPCS __attribute__((pcs("aapcs")))

AAPCS double __real___aeabi_dadd(double a, double b);
AAPCS double __wrap___aeabi_dadd(double a, double b);
AAPCS double __wrap___aeabi_dsub(double a, double b);
AAPCS double __wrap___aeabi_drsub(double a, double b);

#define SIGN 0x8000000000000000ull
#define MANT 0x000FFFFFFFFFFFFFull
#define HIDDEN 0x0010000000000000ull

static uint64_t bits(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

static double real_of(uint64_t u)
{
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}

/* a + b for finite a, b, correctly rounded. */
static uint64_t add_finite(uint64_t a, uint64_t b)
{
    uint64_t ma, mb, m, sign, t;
    int ea, eb, d, e;
    if ((a & ~SIGN) < (b & ~SIGN)) {
        t = a;
        a = b;
        b = t;
    }
    sign = a & SIGN;
    ea = (int)((a >> 52) & 0x7FF);
    eb = (int)((b >> 52) & 0x7FF);
    ma = (a & MANT) | (ea ? HIDDEN : 0u);
    mb = (b & MANT) | (eb ? HIDDEN : 0u);
    ea += !ea;
    eb += !eb;
    ma <<= 3; /* guard, round, sticky */
    mb <<= 3;
    d = ea - eb;
    if (d >= 64) {
        mb = mb != 0u;
    } else if (d > 0) {
        mb = (mb >> d) | ((mb & ((1ull << d) - 1u)) != 0u);
    }
    m = ((a ^ b) & SIGN) ? ma - mb : ma + mb;
    if (m == 0u) {
        return 0u; /* x - x = +0 in round to nearest */
    }
    e = ea;
    if (m >> 56) {
        m = (m >> 1) | (m & 1u);
        ++e;
    }
    while (!(m >> 55) && e > 1) {
        m <<= 1;
        --e;
    }
    if (!(m >> 55)) {
        e = 0; /* subnormal */
    }
    t = m & 7u;
    m >>= 3;
    if (t > 4u || (t == 4u && (m & 1u))) {
        ++m;
        if (m >> 53) {
            m >>= 1;
            ++e;
        } else if (e == 0 && (m >> 52)) {
            e = 1;
        }
    }
    if (e >= 0x7FF) {
        return sign | 0x7FF0000000000000ull;
    }
    return sign | ((uint64_t)e << 52) | (m & MANT);
}

AAPCS double __wrap___aeabi_dadd(double a, double b)
{
    const uint64_t ua = bits(a), ub = bits(b);
    const int ea = (int)((ua >> 52) & 0x7FF), eb = (int)((ub >> 52) & 0x7FF);
    if ((ea - eb == 33 || eb - ea == 33) && ea != 0x7FF && eb != 0x7FF) {
        return real_of(add_finite(ua, ub));
    }
    return __real___aeabi_dadd(a, b);
}

AAPCS double __wrap___aeabi_dsub(double a, double b)
{
    return __wrap___aeabi_dadd(a, real_of(bits(b) ^ SIGN));
}

AAPCS double __wrap___aeabi_drsub(double a, double b)
{
    return __wrap___aeabi_dadd(b, real_of(bits(a) ^ SIGN));
}
