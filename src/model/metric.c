/*
 * metric.c - the table of run metrics (metric.h).
 */
#include "model/metric.h"

#include <string.h>

static const fs_metric_info metrics[] = {
#define FS_METRIC_ROW(m, unit, what) {#m, unit, what, true},
	FS_SUMMARY_METRICS(FS_METRIC_ROW)
#undef FS_METRIC_ROW
	{FS_METRIC_STABLE, "", "1 when every stand mode decays (sweep only)", false},
};
#define N_METRICS (sizeof metrics / sizeof metrics[0])

const fs_metric_info *fs_metrics(size_t *n)
{
	*n = N_METRICS;
	return metrics;
}

const fs_metric_info *fs_metric_find(const char *name)
{
	for (size_t i = 0; name && i < N_METRICS; i++)
		if (!strcmp(name, metrics[i].name))
			return &metrics[i];
	return NULL;
}

#define FS_METRIC_NAME(m, unit, what) #m " "
const char *fs_summary_metric_names(void)
{
	return FS_SUMMARY_METRICS(FS_METRIC_NAME);
}

const char *fs_metric_names(void)
{
	return FS_SUMMARY_METRICS(FS_METRIC_NAME) FS_METRIC_STABLE;
}
#undef FS_METRIC_NAME
