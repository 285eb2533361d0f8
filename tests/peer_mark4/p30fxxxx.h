/* The test harness's stand-in for the dsPIC30F's register header: only
 * what the peer firmware's host-command interpreter reads (the limit
 * switch pins, through hardhome.h's LMT_MA..LMT_MF). Written for rhino's
 * tests; no part of the peer firmware. */
#ifndef P30FXXXX_H
#define P30FXXXX_H

struct shim_portb {
	unsigned RB0 : 1, RB1 : 1, RB2 : 1, RB3 : 1, RB4 : 1, RB5 : 1;
};
extern struct shim_portb PORTBbits;
extern unsigned int ADPCFG;

#endif
