/*
 * fidelity.h - how faithful the stand is to flight (docs/fidelity.md): the
 * stand and the flight run of one preset on the same thrust curve,
 * compared channel by channel and mode by mode, beside the ratio the
 * theory predicts.
 *
 * Channels, each taken as its elastic part (the part a stand can
 * reproduce; docs/fidelity.md §3):
 *   F_interface  the force the vehicle receives at the attach point: the
 *                strut force less the motor's rigid-body load the
 *                compensated analog applies (F − F_rb; F uncompensated),
 *                against the flight link force
 *   x0           the attach point x_m − F_interface / K_om relative to the
 *                centre of mass of motor and vehicle
 *   xdd_m        the motor's acceleration relative to the centre of mass
 *   xdd_<mass>   each vehicle mass's acceleration relative to it
 * Modes: the elastic modes of the free-free vehicle with its motor; both
 * responses projected on the flight mode shapes (modes.h).
 *
 * Prediction (docs/fidelity.md §2): with e, the reference's parameter, and
 * L^ = M^_m the motor mass the compensated analog carries (0 without
 * compensation), every elastic modal force of the stand is
 *     1 + e (M_m − L^) / (M_v + L^)
 * times that of flight: 1 + e M_m / M_v uncompensated, 1 compensated with
 * an exact M^_m.
 */
#ifndef FS_FIDELITY_H
#define FS_FIDELITY_H

#include "model/config.h"
#include "base/status.h"

#define FS_FIDELITY_NAME_MAX (FS_NAME_MAX + 8)
/* Largest half-width of the window searched for the lag of best
 * alignment, s; the window is a quarter of the period of the highest
 * elastic mode when that is shorter (a wider one could lock on a
 * neighbouring cycle). */
#define FS_FIDELITY_LAG_MAX_S 0.005

typedef struct {
	char name[FS_FIDELITY_NAME_MAX];
	char unit[16];
	double stand_peak, flight_peak; /* largest |elastic part|           */
	double stand_pp, flight_pp;     /* peak to peak                      */
	double stand_rms, flight_rms;
	double ratio_peak, ratio_pp, ratio_rms; /* stand / flight            */
	double nrmse;   /* RMS(stand − flight) / RMS(flight), over the run   */
	double lag_s;   /* lag of best alignment, > 0: the stand lags        */
} fs_fidelity_channel;

typedef struct {
	double freq_flight_hz, freq_stand_hz; /* damped, frozen at t = 0    */
	double zeta_flight, zeta_stand;       /* NAN: no stand counterpart  */
	double freq_shape_hz;  /* undamped frequency of the flight shape      */
	double amp_flight, amp_stand; /* largest |modal coordinate|           */
	double amplitude_ratio;       /* amp_stand / amp_flight               */
} fs_fidelity_mode;

typedef struct {
	int n_channels;
	fs_fidelity_channel ch[4 + FS_MAX_MASSES];
	int n_modes;
	fs_fidelity_mode mode[FS_MAX_MASSES];
	fs_compensation compensation;
	double e, f, mass_error;
	double mm_over_mv;          /* M_m0 / M_v                            */
	double predicted_ratio;     /* at ignition (M_m0)                    */
	double predicted_ratio_end; /* at burnout, or at the end of the run if
				       the curve burns longer (M_m then)    */
	double lag_window_s;        /* half-width searched for lag_s          */
	double wall_ms;             /* both runs and the comparison           */
} fs_fidelity;

/* The predicted stand/flight ratio of every elastic modal force for motor
 * mass mm, vehicle mass mv, reference e, and the motor mass the analog
 * carries lhat (0 without compensation). */
double fs_fidelity_predict(double mm, double mv, double e, double lhat);

/* Runs cfg on the stand and in flight (two threads) and compares them into
 * out.  cfg must have passed fs_preset_finish; its run.mode is ignored.
 * Stops with FS_ERR_CANCELLED when *cancel becomes non-zero (cancel may be
 * NULL).  On failure out is unspecified and err says why. */
fs_status fs_fidelity_compute(const fs_config *cfg, volatile const int *cancel,
			      fs_fidelity *out /* OUT */, fs_error *err);

/* Channel of out by name, or NULL. */
const fs_fidelity_channel *fs_fidelity_channel_find(const fs_fidelity *out,
						    const char *name);

#endif
