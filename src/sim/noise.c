/*
 * noise.c - the sensors' reproducible noise (noise.h).
 */
#include "sim/noise.h"

#include <math.h>
#include <stdint.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

void fs_noise_init(fs_noise *n, double seed, unsigned salt, double bw, double rms)
{
	uint64_t x = (uint64_t)(fabs(seed) * 1e6) * 6364136223846793005ULL +
		     (uint64_t)salt * 1442695040888963407ULL + 1;
	for (int i = 0; i < FS_NOISE_TERMS; i++) {
		x = x * 6364136223846793005ULL + 1442695040888963407ULL;
		double u = (double)(x >> 11) / 9007199254740992.0; /* [0, 1) */
		x = x * 6364136223846793005ULL + 1442695040888963407ULL;
		double v = (double)(x >> 11) / 9007199254740992.0;
		n->w[i] = 2 * M_PI * bw * (i + u) / FS_NOISE_TERMS;
		n->p[i] = 2 * M_PI * v;
	}
	/* a sum of N unit sinusoids of random phase has RMS sqrt(N/2) */
	n->amp = rms / sqrt(FS_NOISE_TERMS / 2.0);
}

double fs_noise_eval(const fs_noise *n, double t)
{
	if (n->amp == 0)
		return 0;
	double v = 0;
	for (int i = 0; i < FS_NOISE_TERMS; i++)
		v += sin(n->w[i] * t + n->p[i]);
	return n->amp * v;
}

void fs_sensor_noises(const fs_sensor_spec *s, fs_noise *force, fs_noise *accel)
{
	fs_noise_init(force, s->seed, 1, s->noise_bandwidth_hz, s->force_noise);
	fs_noise_init(accel, s->seed, 2, s->noise_bandwidth_hz, s->accel_noise);
}
