/*
 * test_rig_const.c - the throwaway backend of tests/recipes/rig_const.c,
 * as the recipe's test: the registry finds it by its spec and refuses a
 * bad argument, and one read gives the constant force with a new
 * sequence number.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <string.h>

#include "live/rig.h"

static void const_reads_its_force(void **state)
{
	(void)state;
	fs_rig_spec s;
	fs_error err;
	assert_int_equal(fs_rig_from_spec("const:12.5", &s, &err), FS_OK);
	assert_string_equal(s.backend->name, "const");
	assert_int_equal(fs_rig_from_spec("const:lots", &s, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "expected a force"));
	fs_rig_params p = {.period_s = 1e-3, .path = "12.5"};
	void *rig = NULL;
	assert_int_equal(s.backend->ops->open(&rig, &p, &err), FS_OK);
	assert_int_equal(s.backend->ops->start(rig, &err), FS_OK);
	fs_rig_sample a, b;
	assert_int_equal(s.backend->ops->read(rig, &a), FS_RIG_NEW);
	assert_int_equal(s.backend->ops->read(rig, &b), FS_RIG_NEW);
	assert_true(a.F == 12.5 && b.F == 12.5 && b.seq == a.seq + 1);
	s.backend->ops->close(rig);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(const_reads_its_force),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
