/* bumpsim: files and documents made from a study's results.
 *
 * Every file is written completely or not at all (atomic_file.h). Numbers in
 * CSV files carry 9 significant digits.
 */
#ifndef BUMPSIM_OUTPUT_H
#define BUMPSIM_OUTPUT_H

#include <stddef.h>

#include "bumpsim/sim.h"
#include "bumpsim/status.h"
#include "bumpsim/assess.h"
#include "bumpsim/study.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Writes v with 9 significant digits exactly as printf's %.9g (glibc:
 * correctly rounded from the binary value, ties to even), but "-0" is
 * written "0". buf holds at least 32 chars; returns the length. */
int bs_format_number(char *buf, double v);

/* Writes the n numbers v[0..n) as bs_format_number does, each followed by
 * sep but the last, which is followed by end (a data line: sep ' ', end
 * '\n'). No terminating NUL; buf holds at least 32 n chars; returns the
 * length. */
size_t bs_format_row(char *buf, const double *v, size_t n, char sep, char end);

/* rows lines of n numbers each, row-major in v (v[r n + i]), each line as
 * bs_format_row writes it: the same bytes as rows calls, in one. buf holds
 * at least 32 rows n chars; returns the length. */
size_t bs_format_rows(char *buf, const double *v, size_t rows, size_t n, char sep, char end);

/* Writes v as people write it: the shortest %.Ng (N = 1 .. 17) that reads
 * back as v, so 0.3 is "0.3", not "0.29999999999999999". For messages.
 * buf holds at least 32 chars; returns the length. */
int bs_format_shortest(char *buf, double v);

/* Header of the time-series CSV (no newline). */
const char *bs_series_csv_header(void);

/* One time series as CSV (header bs_series_csv_header). */
bs_status bs_write_series_csv(const char *path, const bs_series *s, bs_error *err);

/* A series of named columns (the half car's) as CSV, the names as header. */
bs_status bs_write_channels_csv(const char *path, const bs_channels *c, bs_error *err);

/* The per-speed summary as CSV: one row per speed, the keys of summary.json. */
bs_status bs_write_summary_csv(const char *path, const bs_study *st, bs_error *err);

/* summary.json as a string (free() it): scenario, static state, one entry per
 * speed (speed_kmh, body_az_max_ms2, ..., events, stats), totals. */
char *bs_study_summary_json(const bs_study *st, bs_error *err);

/* Writes the study into dir (created if needed): summary.json, summary.csv,
 * scenario.ini (the effective scenario) and, if the study kept them,
 * series_<speed>kmh.csv. */
bs_status bs_study_write(const bs_study *st, const char *dir, bs_error *err);

/* assess.json as a string (free() it): scenario, model, the judged vehicles'
 * design speeds, punishment, risks and sweeps at their seats, the comfort
 * verdict, the rules report (rules_json, may be NULL) and statistics
 * (docs/assess.md). */
char *bs_assessment_json(const bs_assessment *a, const char *rules_json, bs_error *err);

/* Writes assess.json and assess.csv (one row per vehicle and sweep speed) into dir. */
bs_status bs_assessment_write(const bs_assessment *a, const char *rules_json, const char *dir,
                              bs_error *err);

void bs_series_file_name(char *buf, size_t size, double speed_kmh);

/* mkdir -p. */
bs_status bs_make_dirs(const char *dir, bs_error *err);

/* The lock file of an output directory, DIR/.bumpsim.lock. */
#define BS_OUTPUT_LOCK_NAME ".bumpsim.lock"

/* Takes the output directory dir for one writer: creates it (bs_make_dirs)
 * and holds an exclusive flock() on dir/.bumpsim.lock, so two runs into one
 * directory cannot mix their files. Waits up to wait_s seconds (0: not at
 * all) for another holder. On success *fd is the lock's descriptor: keep it
 * open while writing, then bs_output_dir_unlock. Errors: BS_EIO; *busy
 * (may be NULL) is 1 when the lock is held by another process, 0 for other
 * errors (the directory cannot be made, the lock file is not a regular
 * file). The lock goes with the process: a killed run never leaves the
 * directory locked. */
bs_status bs_output_dir_lock(const char *dir, double wait_s, int *fd, int *busy, bs_error *err);

/* Releases the lock; fd < 0 does nothing. */
void bs_output_dir_unlock(int fd);

#ifdef __cplusplus
}
#endif
#endif
