/* rhino's test shim for the peer Mark IV firmware (rhinochip-os gpcore):
 * the hardware under its host-command interpreter, so that gpcore/shell.c
 * runs on the host. Written for rhino's tests; no part of the peer
 * firmware, and never linked into rhino or rhino-play.
 *
 * - The host line (UART2, gpcore/hostcom.c's functions): commands are read
 *   from standard input, replies written to standard output, flushed.
 * - The motor controller link (UART1, mcuicom.c's functions): answered
 *   here by a small model of the motor control program: `A<m>,n` sets
 *   motor m's destination, `B<m>,n` adds to it, `F<m>` reads it back,
 *   `R<m>` reads the actual position, `X<m>` answers 1 while the motor
 *   moves, `MC`/`MI` start every motor whose destination differs; a move
 *   takes one status query (`X<m>`) per 100 counts of its longest motor,
 *   all motors of it along the straight line from start to destination.
 * - Hard home (hardhome.c): every motor at 0, destination 0.
 *
 * Standard error gets a log: `> CMD` for each host command the shell
 * takes, `= MSG` for each message to the motor controller, and at the end
 * of input `final` with each motor's actual and destination counts and
 * the gripper's status. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "types.h"
#include "gpcore/controller_status.h"
#include "p30fxxxx.h"

struct shim_portb PORTBbits;
unsigned int ADPCFG;

void shell_run_interactive(void);
static void shim_final(void);

/* ---- the host line ---- */

static char host_line[256];
static int host_used = 0;
static int host_ready = 0; /* a whole command is in host_line */

static void host_fill(void)
{
	while (!host_ready) {
		int c = getchar();
		if (c == EOF) {
			shim_final();
			exit(0);
		}
		if (host_used < (int)sizeof host_line - 1)
			host_line[host_used++] = (char)c;
		if (c == '\r')
			host_ready = 1;
	}
}

bool_t hostcom_cmd_available(void)
{
	host_fill();
	return host_ready;
}

int hostcom_read_cmd(char buf[], int size, bool_t *full)
{
	int n = host_used < size ? host_used : size;
	memcpy(buf, host_line, n);
	*full = n == host_used;
	fprintf(stderr, "> %.*s\n", host_used - 1, host_line);
	host_used = 0;
	host_ready = 0;
	return n;
}

int hostcom_send(const char *const data)
{
	int n = (int)strlen(data);
	fwrite(data, 1, n, stdout);
	fflush(stdout);
	return n;
}

/* ---- the motor controller ---- */

static int actual[6], from[6], dest[6];
static int ticks = 0, ticks_total = 0; /* the move under way, in status queries */
static char reply[64];
static int reply_ready = 0;

static void advance(void)
{
	int m;
	if (ticks_total == 0)
		return;
	++ticks;
	for (m = 0; m < 6; ++m)
		actual[m] = from[m] + (int)((long)(dest[m] - from[m]) * ticks / ticks_total);
	if (ticks >= ticks_total)
		ticks = ticks_total = 0;
}

static void answer(int value)
{
	snprintf(reply, sizeof reply, "%d\r", value);
	reply_ready = 1;
}

int mcuicom_send(const char *const data)
{
	int n = (int)strlen(data);
	int m = data[1] - 'A';
	int motor = n >= 2 && 0 <= m && m < 6;
	fprintf(stderr, "= %.*s\n", data[n - 1] == '\r' ? n - 1 : n, data);
	if (data[0] == 'M' && (data[1] == 'C' || data[1] == 'I')) {
		int longest = 0, k;
		for (k = 0; k < 6; ++k) {
			int d = abs(dest[k] - actual[k]);
			if (d > longest)
				longest = d;
			from[k] = actual[k];
		}
		ticks = 0;
		ticks_total = longest == 0 ? 0 : 1 + longest / 100;
	} else if (!motor) {
		/* mode, gain and stop messages: nothing the model keeps */
	} else if (data[0] == 'A' && data[2] == ',') {
		dest[m] = atoi(data + 3);
	} else if (data[0] == 'B' && data[2] == ',') {
		dest[m] += atoi(data + 3);
	} else if (data[0] == 'F') {
		answer(dest[m]);
	} else if (data[0] == 'R') {
		answer(actual[m]);
	} else if (data[0] == 'X') {
		if (m == 0)
			advance();
		answer(ticks_total != 0 && actual[m] != dest[m]);
	} else if (data[0] == 'Q') {
		answer(MOTOR_TRAPEZOIDAL);
	}
	return n;
}

bool_t mcuicom_cmd_available(void)
{
	return reply_ready;
}

int mcuicom_read_cmd(char buf[], int size, bool_t *full)
{
	int n = (int)strlen(reply);
	if (n > size)
		n = size;
	memcpy(buf, reply, n);
	*full = 1;
	reply_ready = 0;
	return n;
}

void mcuicom_setup(void) {}

/* ---- hard home ---- */

void hardhome(void)
{
	int m;
	for (m = 0; m < 6; ++m)
		actual[m] = dest[m] = 0;
	ticks = ticks_total = 0;
}

void lmtswitch_setup(void) {}

static void shim_final(void)
{
	fprintf(stderr, "final");
	int m;
	for (m = 0; m < 6; ++m)
		fprintf(stderr, " %c%d/%d", 'A' + m, actual[m], dest[m]);
	fprintf(stderr, " gripper %s\n", controller.gripper_status == GRIPPER_CLOSED ? "closed" : "open");
}

int main(void)
{
	controller_status_setup();
	shell_run_interactive();
	return 0;
}
