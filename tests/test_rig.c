/*
 * test_rig.c - the registry of rig backends (rig.h, rig.c): every row's
 * operations carry this build's interface version and every operation a
 * backend must have, names are unique and found, and fs_rig_from_spec,
 * fs_rig_spec_option and fs_rig_spec_text read and write the specs the
 * CLI's --backend and the Live screen's b take ("sim", "replay:FILE",
 * "udp:HOST:PORT[,bind=ADDR][,wait_us=N]", docs/live.md and
 * docs/live-protocol.md), refusing the rest with a message that says what
 * would be right.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include "live/rig.h"
#include "test-util.h"

static void rows_are_complete(void **state)
{
	(void)state;
	size_t n = 0;
	const fs_rig_backend *b = fs_rig_backends(&n);
	assert_true(n >= 3);
	for (size_t i = 0; i < n; i++) {
		const fs_rig_ops *o = b[i].ops;
		assert_non_null(b[i].name);
		assert_non_null(b[i].what);
		assert_non_null(b[i].parse);
		assert_non_null(o);
		assert_int_equal(o->version, FS_RIG_OPS_VERSION);
		assert_true(o->open && o->start && o->read && o->write && o->stop &&
			    o->close && o->fault_text && o->native_period &&
			    o->delay_samples && o->ignite && o->recorded_tare);
		assert_ptr_equal(fs_rig_find(b[i].name), &b[i]);
		for (size_t j = 0; j < i; j++)
			assert_string_not_equal(b[i].name, b[j].name);
	}
	assert_null(fs_rig_find("nosuch"));
	/* the list for messages names every row, its argument, in order */
	const char *list = fs_rig_spec_list(), *at = list;
	for (size_t i = 0; i < n; i++) {
		char want[64];
		snprintf(want, sizeof want, "%s%s%s%s", i == 0 ? "" : i + 1 == n ? " or " : ", ",
			 b[i].name, b[i].arg ? ":" : "", b[i].arg ? b[i].arg : "");
		if (strncmp(at, want, strlen(want)) != 0)
			fail_msg("'%s' lacks '%s' at %d", list, want, (int)(at - list));
		at += strlen(want);
	}
	assert_int_equal(*at, '\0');
	assert_non_null(strstr(list, "sim, replay:FILE")); /* today's rows */
}

/* What each row takes, as --backend gives it. */
static void specs_resolve(void **state)
{
	(void)state;
	fs_rig_spec s;
	fs_error err;
	assert_int_equal(fs_rig_from_spec("sim", &s, &err), FS_OK);
	assert_string_equal(s.backend->name, "sim");
	assert_string_equal(s.arg, "");
	assert_true(s.backend->flags & FS_RIG_LOCKSTEP);
	assert_int_equal(fs_rig_from_spec("replay:/data/a run.log", &s, &err), FS_OK);
	assert_string_equal(s.backend->name, "replay");
	assert_string_equal(s.arg, "/data/a run.log");
	assert_int_equal(fs_rig_from_spec("udp:127.0.0.1:9750,wait_us=100", &s, &err), FS_OK);
	assert_string_equal(s.backend->name, "udp");
	assert_string_equal(s.arg, "127.0.0.1:9750,wait_us=100");
	assert_false(s.backend->flags & FS_RIG_LOCKSTEP); /* the rig says, once open */
	char text[FS_RIG_SPEC_MAX + 16];
	fs_rig_spec_text(&s, text, sizeof text);
	assert_string_equal(text, "udp:127.0.0.1:9750,wait_us=100");
	/* and the registry's refusals: the spec is left as it was */
	const struct { const char *spec, *says; } bad[] = {
		{"simulator", "expected sim, replay:FILE"},
		{"", "expected sim, replay:FILE"},
		{"sim:fast", "takes no argument"},
		{"replay:", "recording is missing"},
		{"udp:", "address is missing"},
		{"udp:nowhere", "HOST:PORT"},
		{"udp:127.0.0.1:9750,speed=9", "expected bind=ADDR or wait_us=N"},
	};
	for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		fs_error_clear(&err);
		assert_int_equal(fs_rig_from_spec(bad[i].spec, &s, &err), FS_ERR_INPUT);
		if (!strstr(err.msg, bad[i].says))
			fail_msg("'%s': %s (expected '%s')", bad[i].spec, err.msg, bad[i].says);
		assert_string_equal(s.backend->name, "udp");
	}
	char big[FS_RIG_SPEC_MAX + 16];
	memset(big, 'x', sizeof big);
	memcpy(big, "replay:", 7);
	big[sizeof big - 1] = '\0';
	assert_int_equal(fs_rig_from_spec(big, &s, &err), FS_ERR_INPUT);
}

/* --bind as an option of the backends that take options. */
static void options_append(void **state)
{
	(void)state;
	fs_rig_spec s;
	fs_error err;
	assert_int_equal(fs_rig_from_spec("sim", &s, &err), FS_OK);
	assert_int_equal(fs_rig_spec_option(&s, "bind", "0.0.0.0", &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "takes no options"));
	assert_string_equal(s.arg, "");
	assert_int_equal(fs_rig_from_spec("udp:127.0.0.1:9750", &s, &err), FS_OK);
	assert_int_equal(fs_rig_spec_option(&s, "bind", "0.0.0.0", &err), FS_OK);
	assert_string_equal(s.arg, "127.0.0.1:9750,bind=0.0.0.0");
	assert_int_equal(fs_rig_spec_option(&s, "bind", "not-an-address", &err), FS_ERR_INPUT);
	assert_string_equal(s.arg, "127.0.0.1:9750,bind=0.0.0.0");
	char text[FS_RIG_SPEC_MAX + 16];
	fs_rig_spec_text(&s, text, sizeof text);
	fs_rig_spec t;
	assert_int_equal(fs_rig_from_spec(text, &t, &err), FS_OK);
	assert_ptr_equal(t.backend, s.backend);
	assert_string_equal(t.arg, s.arg);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(rows_are_complete),
		cmocka_unit_test(specs_resolve),
		cmocka_unit_test(options_append),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
