/*
 * yamlpos.h - where a libfyaml node sits in its file, for the readers of
 * YAML files (preset.c, tour.c) to name file:line:col in their errors.
 */
#ifndef FS_YAMLPOS_H
#define FS_YAMLPOS_H

#include <libfyaml.h>

/* 1-based line and column of n's first scalar (a mapping's first key, a
 * sequence's first item); 0 and 0 when it has none. */
void fs_yaml_node_pos(struct fy_node *n, int *line /* OUT */, int *col /* OUT */);

#endif
