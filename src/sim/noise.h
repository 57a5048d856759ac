/*
 * noise.h - the sensors' smooth, reproducible noise (config.h,
 * fs_sensor_spec): a sum of FS_NOISE_TERMS sinusoids at frequencies spread
 * over (0, bandwidth], with phases from a linear congruential sequence of
 * the seed, scaled so that the RMS is the one asked for.
 *
 * One model for every user: the offline stand's instruments (system.c)
 * and the simulated rig's sensors (live/rig_sim.c) evaluate the same
 * function, so a live sim firing and an offline run of one preset see the
 * same n_F(t) and n_a(t) to the last bit.
 */
#ifndef FS_NOISE_H
#define FS_NOISE_H

#include "model/config.h"

typedef struct {
	double w[FS_NOISE_TERMS];  /* angular frequencies, rad/s            */
	double p[FS_NOISE_TERMS];  /* phases, rad                           */
	double amp;                /* per term: rms / sqrt(FS_NOISE_TERMS/2) */
} fs_noise;

/* One noise channel: salt tells channels of one seed apart (1 force,
 * 2 acceleration, as fs_sensor_noises uses them), rms is in the channel's
 * units (0: silent). */
void fs_noise_init(fs_noise *n /* OUT */, double seed, unsigned salt,
		   double bandwidth_hz, double rms);

/* The noise at time t, s (0 when silent).  Pure: no state, no allocation;
 * safe on the live loop's thread. */
double fs_noise_eval(const fs_noise *n, double t);

/* The force and acceleration noises of a sensors: section. */
void fs_sensor_noises(const fs_sensor_spec *s, fs_noise *force /* OUT */,
		      fs_noise *accel /* OUT */);

#endif
