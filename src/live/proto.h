/*
 * proto.h - the rig wire protocol (docs/live-protocol.md, docs/live-protocol.md): one
 * UDP datagram per sample and per direction between the stand computer
 * (the `udp` rig backend, rig_udp.c) and a rig (`flightstand rig`, or a
 * vendor's controller).
 *
 * A datagram is a 24-byte header (magic, version, type, payload length,
 * sequence number, the sender's CLOCK_MONOTONIC time), a payload of the
 * type's fixed size, and a CRC-32 (zlib's crc32, the ISO-HDLC polynomial)
 * of everything before it.  Every field is big-endian (network byte
 * order); doubles are IEEE-754 binary64 sent as their 64 bits.
 *
 * Pure functions on caller buffers: no allocation, no system call, safe on
 * the real-time thread.
 */
#ifndef FS_PROTO_H
#define FS_PROTO_H

#include <stddef.h>
#include <stdint.h>

#define FS_PROTO_MAGIC 0x46535444u /* "FSTD"                             */
#define FS_PROTO_VERSION 2u /* 2: SAMPLE carries x_a (the LVDT)       */
#define FS_PROTO_HEADER 24u        /* bytes before the payload           */
#define FS_PROTO_CRC 4u            /* bytes after it                     */
#define FS_PROTO_NAME 48u          /* bytes of a name or text field      */
#define FS_PROTO_MAX 128u          /* the largest datagram               */

/* X-macro: enum, wire value, name, payload bytes. */
#define FS_PROTO_TYPES(X)                                  \
	X(FS_MSG_HELLO, 1, "hello", 8 + FS_PROTO_NAME)     \
	X(FS_MSG_WELCOME, 2, "welcome", 16 + FS_PROTO_NAME) \
	X(FS_MSG_START, 3, "start", 0)                     \
	X(FS_MSG_STOP, 4, "stop", 0)                       \
	X(FS_MSG_SAMPLE, 5, "sample", 72)                  \
	X(FS_MSG_COMMAND, 6, "command", 16)                \
	X(FS_MSG_HEARTBEAT, 7, "heartbeat", 0)             \
	X(FS_MSG_FAULT, 8, "fault", 4 + FS_PROTO_NAME)

typedef enum {
#define FS_PROTO_ENUM(e, v, name, len) e = v,
	FS_PROTO_TYPES(FS_PROTO_ENUM)
#undef FS_PROTO_ENUM
} fs_msg_type;

/* SAMPLE flags */
enum {
	FS_SMP_F_CLIPPED = 1u << 0, /* the force ADC at full scale          */
	FS_SMP_A_CLIPPED = 1u << 1, /* the accel ADC at full scale          */
	FS_SMP_FIRING = 1u << 2     /* the motor has been ignited           */
};
/* COMMAND flags */
enum {
	FS_CMD_IGNITE = 1u << 0 /* fire the motor (repeated until the rig's
				   samples say FS_SMP_FIRING)              */
};
/* WELCOME modes */
enum { FS_MODE_FREE = 0, FS_MODE_LOCKSTEP = 1 };

typedef struct {
	double t_rig_s;      /* the rig's sample time since START, s         */
	double F;            /* strut force, the preset's force unit         */
	double xdd_m;        /* motor acceleration, length/s^2               */
	double T_true;       /* thrust when the rig knows it, else NaN       */
	double x_m_true;     /* motor position when known, else NaN          */
	uint64_t cmd_seq;    /* the last COMMAND applied (0: none yet)       */
	uint64_t cmd_t_ns;   /* that COMMAND's header time, echoed           */
	uint32_t dwell_ns;   /* from its arrival to this datagram's send     */
	uint32_t flags;      /* FS_SMP_*                                     */
	double x_a;          /* actuator position (LVDT), length, else NaN   */
} fs_msg_sample;

typedef struct {
	double x0_cmd;       /* actuator command, length                     */
	uint32_t flags;      /* FS_CMD_*                                     */
} fs_msg_command;

typedef struct {
	uint64_t period_ns;  /* the sample period the computer runs at       */
	char preset[FS_PROTO_NAME]; /* its preset's name (NUL-padded)        */
} fs_msg_hello;

typedef struct {
	uint64_t period_ns;  /* the period the rig will run at               */
	uint32_t mode;       /* FS_MODE_*                                    */
	uint32_t delay_samples; /* the rig's command transport delay         */
	char rig[FS_PROTO_NAME];
} fs_msg_welcome;

typedef struct {
	uint32_t code;       /* the rig's fault code (nonzero)               */
	char text[FS_PROTO_NAME];
} fs_msg_fault;

typedef struct {
	fs_msg_type type;
	uint64_t seq;        /* SAMPLE/COMMAND: the sample number (1, 2, ...);
				control messages: the sender's own count    */
	uint64_t t_ns;       /* the sender's CLOCK_MONOTONIC at send, ns     */
	union {
		fs_msg_sample sample;
		fs_msg_command command;
		fs_msg_hello hello;
		fs_msg_welcome welcome;
		fs_msg_fault fault;
	} u;
} fs_msg;

/* Why a datagram was refused (FS_PROTO_OK: it was not). */
#define FS_PROTO_RESULTS(X)                                    \
	X(FS_PROTO_OK, "ok")                                   \
	X(FS_PROTO_SHORT, "shorter than header + CRC")         \
	X(FS_PROTO_BAD_MAGIC, "wrong magic")                   \
	X(FS_PROTO_BAD_VERSION, "unknown version")             \
	X(FS_PROTO_BAD_TYPE, "unknown type")                   \
	X(FS_PROTO_BAD_LENGTH, "payload length wrong for its type") \
	X(FS_PROTO_BAD_CRC, "CRC-32 mismatch")

typedef enum {
#define FS_PROTO_RENUM(e, text) e,
	FS_PROTO_RESULTS(FS_PROTO_RENUM)
#undef FS_PROTO_RENUM
} fs_proto_result;

const char *fs_proto_result_text(fs_proto_result r);
/* The type's name ("sample"), or "?" for a value that is none. */
const char *fs_proto_type_name(int type);
/* The payload size of a type, or -1 when it is not one. */
int fs_proto_payload_len(int type);

/* Encodes m into buf (cap bytes); returns the datagram's length, 0 when
 * cap is too small or m->type unknown (buf then unspecified). */
size_t fs_proto_encode(const fs_msg *m, uint8_t *buf, size_t cap);

/* Decodes a datagram of len bytes into *out; checks, in this order, the
 * length, the magic, the version, the type, the payload length against
 * the type and the CRC.  *out is meaningful only on FS_PROTO_OK. */
fs_proto_result fs_proto_decode(const uint8_t *buf, size_t len, fs_msg *out /* OUT */);

#endif
