/* yamlpos.c - the position of a YAML node (yamlpos.h). */
#include "files/yamlpos.h"

void fs_yaml_node_pos(struct fy_node *n, int *line, int *col)
{
	*line = *col = 0;
	while (n) {
		if (fy_node_get_type(n) == FYNT_SCALAR) {
			struct fy_token *t = fy_node_get_scalar_token(n);
			const struct fy_mark *m = t ? fy_token_start_mark(t) : NULL;
			if (m) {
				*line = m->line + 1;
				*col = m->column + 1;
			}
			return;
		}
		void *it = NULL;
		if (fy_node_get_type(n) == FYNT_MAPPING) {
			struct fy_node_pair *p = fy_node_mapping_iterate(n, &it);
			n = p ? fy_node_pair_key(p) : NULL;
		} else {
			n = fy_node_sequence_iterate(n, &it);
		}
	}
}
