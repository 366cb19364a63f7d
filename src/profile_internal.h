/* Library-internal view of a profile: the tyre reads the vertices directly. */
#ifndef BUMPSIM_PROFILE_INTERNAL_H
#define BUMPSIM_PROFILE_INTERNAL_H

#include "bumpsim/profile.h"

#define BS_PROFILE_BLOCK 32

struct bs_profile {
    size_t n;       /* vertices */
    double *x;      /* m, non-decreasing */
    double *z;      /* m */
    /* Acceleration for range-maximum queries (owned): block maxima of z,
     * BS_PROFILE_BLOCK vertices a block, so memory stays O(n). */
    size_t nblocks;
    double *block_zmax;
    /* Bottom-up segment tree over block_zmax (owned, 2 nblocks values; the
     * leaves are block_tree[nblocks + b]), so a maximum over many whole
     * blocks costs O(log nblocks). */
    double *block_tree;
    /* Within its block, the largest z from the block's start up to vertex k
     * (block_pre[k]) and from vertex k to the block's end (block_suf[k])
     * (owned, n values each), so the partial blocks at a range's ends cost
     * one read each. */
    double *block_pre, *block_suf;
    /* The vertices again as pairs x_k, z_k at xz[2 k], xz[2 k + 1] (owned,
     * 2 n values): the tyre's ray walk loads a vertex in one go. */
    double *xz;
    /* m^2, the largest squared segment length (x_{k+1} - x_k)^2 + (z_{k+1} -
     * z_k)^2 over the polyline (0 with one vertex): the tyre's ray walk skips
     * its closest-point test inside a segment whose ends' squared distances
     * to the hub differ by more. */
    double seg_len2_max;
    /* m, x[0], x[n - 1], z[0], z[n - 1] again, one load each: the tyre's
     * level test at every solve (bs_tire_solve) mostly finds its reach
     * beyond an end. */
    double x_first, x_last, z_first, z_last;
};

/* Index of the last vertex with x <= xq (0 if xq < x[0]); binary search. */
size_t bs_profile_locate(const bs_profile *p, double xq);

/* bs_profile_locate from a hint: *hint holds the last answer (SIZE_MAX:
 * none) and receives this one; the same answer, a few steps from the hint. */
size_t bs_profile_locate_near(const bs_profile *p, double xq, size_t *hint);

/* bs_profile_height_max and bs_profile_flat_under with hints for their
 * searches (bs_profile_locate_near): the same answers. */
double bs_profile_height_max_near(const bs_profile *p, double x0, double x1, size_t *hint0,
                                  size_t *hint1);
int bs_profile_flat_under_near(const bs_profile *p, double xl, double xr, double *zg,
                               size_t *hint);

/* 1 and *zg if the ground inside the disk of radius r about (xc, zc) is
 * the one level line z = *zg under the centre (the centre above it, inside
 * a level segment or beyond an end, every other part of the ground farther
 * than r, with a margin of 5e-10 r); else 0 (also when in doubt, and past
 * 256 segments on either side of the centre's). hint as
 * for bs_profile_locate_near. */
int bs_profile_level_in_disk_near(const bs_profile *p, double xc, double zc, double r,
                                  double *zg, size_t *hint);

/* bs_profile_flat_under_near for a window known to reach onto the profile
 * (xr >= x[0] and xl <= x[n - 1]): the same answer without the tests for
 * the ends. */
int bs_profile_flat_under_within(const bs_profile *p, double xl, double xr, double *zg,
                                 size_t *hint);

/* 1 and *zg if [xl, xr] lies on one horizontal stretch (a level segment or
 * beyond an end) at height *zg; else 0. */
int bs_profile_flat_under(const bs_profile *p, double xl, double xr, double *zg);

#endif
