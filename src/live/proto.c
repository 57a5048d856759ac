/*
 * proto.c - encode and decode the rig wire protocol (proto.h,
 * docs/live-protocol.md).  Fields are written byte by byte, big-endian,
 * so the code is the same on any host; the CRC is zlib's crc32.
 */
#include "live/proto.h"

#include <string.h>
#include <zlib.h>

static void put16(uint8_t *p, uint32_t v) { p[0] = (uint8_t)(v >> 8); p[1] = (uint8_t)v; }
static void put32(uint8_t *p, uint32_t v)
{
	for (int i = 0; i < 4; i++)
		p[i] = (uint8_t)(v >> (24 - 8 * i));
}
static void put64(uint8_t *p, uint64_t v)
{
	for (int i = 0; i < 8; i++)
		p[i] = (uint8_t)(v >> (56 - 8 * i));
}
static void putd(uint8_t *p, double d)
{
	uint64_t v;
	memcpy(&v, &d, sizeof v);
	put64(p, v);
}
static uint32_t get16(const uint8_t *p) { return (uint32_t)p[0] << 8 | p[1]; }
static uint32_t get32(const uint8_t *p)
{
	return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}
static uint64_t get64(const uint8_t *p) { return (uint64_t)get32(p) << 32 | get32(p + 4); }
static double getd(const uint8_t *p)
{
	uint64_t v = get64(p);
	double d;
	memcpy(&d, &v, sizeof d);
	return d;
}

const char *fs_proto_result_text(fs_proto_result r)
{
	static const char *const t[] = {
#define FS_PROTO_RTEXT(e, text) text,
		FS_PROTO_RESULTS(FS_PROTO_RTEXT)
#undef FS_PROTO_RTEXT
	};
	return (unsigned)r < sizeof t / sizeof t[0] ? t[r] : "?";
}

const char *fs_proto_type_name(int type)
{
	switch (type) {
#define FS_PROTO_TNAME(e, v, name, len) case v: return name;
		FS_PROTO_TYPES(FS_PROTO_TNAME)
#undef FS_PROTO_TNAME
	}
	return "?";
}

int fs_proto_payload_len(int type)
{
	switch (type) {
#define FS_PROTO_TLEN(e, v, name, len) case v: return (int)(len);
		FS_PROTO_TYPES(FS_PROTO_TLEN)
#undef FS_PROTO_TLEN
	}
	return -1;
}

static uint32_t crc(const uint8_t *p, size_t n)
{
	return (uint32_t)crc32(crc32(0L, Z_NULL, 0), p, (uInt)n);
}

static void put_name(uint8_t *p, const char *s)
{
	size_t n = strnlen(s, FS_PROTO_NAME - 1);
	memset(p, 0, FS_PROTO_NAME);
	memcpy(p, s, n);
}

static void get_name(char *s, const uint8_t *p)
{
	memcpy(s, p, FS_PROTO_NAME);
	s[FS_PROTO_NAME - 1] = '\0';
}

static void put_payload(const fs_msg *m, uint8_t *p)
{
	switch (m->type) {
	case FS_MSG_SAMPLE: {
		const fs_msg_sample *s = &m->u.sample;
		putd(p, s->t_rig_s);
		putd(p + 8, s->F);
		putd(p + 16, s->xdd_m);
		putd(p + 24, s->T_true);
		putd(p + 32, s->x_m_true);
		put64(p + 40, s->cmd_seq);
		put64(p + 48, s->cmd_t_ns);
		put32(p + 56, s->dwell_ns);
		put32(p + 60, s->flags);
		putd(p + 64, s->x_a);
		break;
	}
	case FS_MSG_COMMAND:
		putd(p, m->u.command.x0_cmd);
		put32(p + 8, m->u.command.flags);
		put32(p + 12, 0);
		break;
	case FS_MSG_HELLO:
		put64(p, m->u.hello.period_ns);
		put_name(p + 8, m->u.hello.preset);
		break;
	case FS_MSG_WELCOME:
		put64(p, m->u.welcome.period_ns);
		put32(p + 8, m->u.welcome.mode);
		put32(p + 12, m->u.welcome.delay_samples);
		put_name(p + 16, m->u.welcome.rig);
		break;
	case FS_MSG_FAULT:
		put32(p, m->u.fault.code);
		put_name(p + 4, m->u.fault.text);
		break;
	default:
		break;
	}
}

size_t fs_proto_encode(const fs_msg *m, uint8_t *buf, size_t cap)
{
	int len = fs_proto_payload_len((int)m->type);
	if (len < 0)
		return 0;
	size_t n = FS_PROTO_HEADER + (size_t)len + FS_PROTO_CRC;
	if (n > cap)
		return 0;
	put32(buf, FS_PROTO_MAGIC);
	buf[4] = FS_PROTO_VERSION;
	buf[5] = (uint8_t)m->type;
	put16(buf + 6, (uint32_t)len);
	put64(buf + 8, m->seq);
	put64(buf + 16, m->t_ns);
	put_payload(m, buf + FS_PROTO_HEADER);
	put32(buf + n - FS_PROTO_CRC, crc(buf, n - FS_PROTO_CRC));
	return n;
}

static void get_payload(fs_msg *m, const uint8_t *p)
{
	switch (m->type) {
	case FS_MSG_SAMPLE: {
		fs_msg_sample *s = &m->u.sample;
		s->t_rig_s = getd(p);
		s->F = getd(p + 8);
		s->xdd_m = getd(p + 16);
		s->T_true = getd(p + 24);
		s->x_m_true = getd(p + 32);
		s->cmd_seq = get64(p + 40);
		s->cmd_t_ns = get64(p + 48);
		s->dwell_ns = get32(p + 56);
		s->flags = get32(p + 60);
		s->x_a = getd(p + 64);
		break;
	}
	case FS_MSG_COMMAND:
		m->u.command.x0_cmd = getd(p);
		m->u.command.flags = get32(p + 8);
		break;
	case FS_MSG_HELLO:
		m->u.hello.period_ns = get64(p);
		get_name(m->u.hello.preset, p + 8);
		break;
	case FS_MSG_WELCOME:
		m->u.welcome.period_ns = get64(p);
		m->u.welcome.mode = get32(p + 8);
		m->u.welcome.delay_samples = get32(p + 12);
		get_name(m->u.welcome.rig, p + 16);
		break;
	case FS_MSG_FAULT:
		m->u.fault.code = get32(p);
		get_name(m->u.fault.text, p + 4);
		break;
	default:
		break;
	}
}

fs_proto_result fs_proto_decode(const uint8_t *buf, size_t len, fs_msg *out)
{
	if (len < FS_PROTO_HEADER + FS_PROTO_CRC)
		return FS_PROTO_SHORT;
	if (get32(buf) != FS_PROTO_MAGIC)
		return FS_PROTO_BAD_MAGIC;
	if (buf[4] != FS_PROTO_VERSION)
		return FS_PROTO_BAD_VERSION;
	int plen = fs_proto_payload_len(buf[5]);
	if (plen < 0)
		return FS_PROTO_BAD_TYPE;
	if (get16(buf + 6) != (uint32_t)plen ||
	    len != FS_PROTO_HEADER + (size_t)plen + FS_PROTO_CRC)
		return FS_PROTO_BAD_LENGTH;
	if (get32(buf + len - FS_PROTO_CRC) != crc(buf, len - FS_PROTO_CRC))
		return FS_PROTO_BAD_CRC;
	memset(out, 0, sizeof *out);
	out->type = (fs_msg_type)buf[5];
	out->seq = get64(buf + 8);
	out->t_ns = get64(buf + 16);
	get_payload(out, buf + FS_PROTO_HEADER);
	return FS_PROTO_OK;
}
