/*
 * gait_player.h: plays a zmpwalk gait.h back on ten RC servos, on an ATmega328P (Arduino Uno,
 * Nano) or an ATmega2560 (Arduino Mega 2560). One implementation for both examples: the Arduino
 * sketch beside this file (zmpwalk_servo.ino) and the plain avr-gcc program
 * examples/firmware/avr/zmpwalk_play.c, whose Makefile takes it from this folder (the Arduino IDE
 * compiles only the files in the sketch's folder). It compiles as C (gnu99) and as C++ (the
 * Arduino IDE's gnu++11). Include it once, after gait.h:
 *
 *   struct gait_servo servo[ZMPWALK_JOINT_COUNT] = {{&PORTD, _BV(2), 0, +1}, ...};
 *   gait_player_start(servo);      pins already outputs; interrupts on (sei) after it
 *   gait_player_dump(put);         with ZMPWALK_DUMP: from the main loop, the rows on put(c)
 *
 * Timer1 runs at F_CPU / 8 (0.5 us per tick at 16 MHz) and does all the timing; the rest of the
 * board is left alone (on an Arduino, millis(), delay() and Serial go on working; analogWrite on
 * the two Timer1 pins does not):
 *
 * - Compare B, every ZMPWALK_PERIOD_US: the row clock. It reads row k and row k + 1 with
 *   ZMPWALK_READ and turns them into pulse widths; the timer itself toggles the row strobe pin
 *   (OC1B: Uno pin 10, Mega pin 12) at that instant. After the last row it stops: the last row is
 *   held (the servos keep getting its pulses).
 * - Compare A: the servo frame. RC servos take one pulse every 20 ms, whatever the table's period
 *   (10 ms by default), so the ten pulses go out one after the other, servo 0 first, in a frame
 *   of 20 ms (longer only when the ten pulses and a 0.5 ms gap take longer: at most 25.5 ms).
 *   At the start of each frame the pulses are interpolated linearly between the two rows around
 *   that instant, so a frame gets the walk's position at its own time whatever the two periods
 *   are (with 10 ms rows and 20 ms frames: exactly every other row).
 *
 * Each edge (the end of one pulse and the start of the next) is due at a timer count. Compare A
 * fires LEAD_TICKS (20 us) before it and the interrupt waits for the count, so another interrupt
 * being served at that moment (the Arduino core's millis() tick, Serial's) does not move the
 * edge; the row clock's interrupt lets it in (ISR_NOBLOCK). A pulse is as long as its value to
 * within a few CPU cycles.
 *
 * Values: with `servo` (preset rc_pwm_us) the table holds pulse widths [us]; with q15 and qN the
 * angles go through the rc_pwm_us map, 1500 us at angle 0 and 2000 us per pi rad. Then, in every
 * format, each joint's trim and sign: pulse = 1500 us + trim + sign * (pulse from the table -
 * 1500 us), kept within 500 ... 2500 us, the servo's travel.
 *
 * With ZMPWALK_DUMP defined, gait_player_dump(put) sends "zmpwalk N rows every P us", then
 * "row k v0 ... v9" (the values as ZMPWALK_READ reads them) for each row the row clock has
 * passed, then "end" after the last one.
 *
 * A firmware that corrects the rows (IMU feedback, stabilizer.h) defines, before including this
 * file, GAIT_PLAYER_ROW(k, codes): called by the row clock for row k, in order, it writes the
 * row's codes as they are to be played into codes[ZMPWALK_JOINT_COUNT]. It runs in the row
 * clock's interrupt with interrupts on, so it may take a good part of a row without moving a
 * servo edge. The row is played as it returns and, towards row k + 1, the table's own step is
 * added to it: the correction is held over the row, the table's motion still interpolated. The
 * dump then sends the rows as played.
 */
#ifndef GAIT_PLAYER_H
#define GAIT_PLAYER_H

#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>

#ifndef ZMPWALK_JOINT_COUNT
#error "gait_player.h: include gait.h first"
#endif
#if F_CPU % 8000000UL != 0
#error "gait_player.h: F_CPU must be a multiple of 8 MHz (Timer1 ticks at F_CPU / 8)"
#endif
#define GP_TICKS_PER_US ((uint16_t)(F_CPU / 8000000UL))
#define GP_ROW_TICKS ((uint32_t)ZMPWALK_PERIOD_US * GP_TICKS_PER_US)
#if ZMPWALK_PERIOD_US * (F_CPU / 8000000UL) > 65535
#error "gait_player.h: ZMPWALK_PERIOD_US is over 32767 us at 16 MHz (Timer1 is 16 bits)"
#endif
#define GP_FRAME_TICKS (20000u * GP_TICKS_PER_US) /* RC servo frame: 20 ms */
#define GP_GAP_TICKS (500u * GP_TICKS_PER_US)     /* least gap after the tenth pulse */
#define GP_START_TICKS (1000u * GP_TICKS_PER_US)  /* row 0 and frame 0, 1 ms after start */
#define GP_LEAD_TICKS (20u * GP_TICKS_PER_US)     /* compare A this early before an edge */
#define GP_CENTRE_TICKS (1500 * GP_TICKS_PER_US)
#define GP_MIN_TICKS (500 * GP_TICKS_PER_US)
#define GP_MAX_TICKS (2500 * GP_TICKS_PER_US)
#define GP_SERVOS ZMPWALK_JOINT_COUNT

#if defined(ZMPWALK_FORMAT_SERVO)
#if !defined(ZMPWALK_SERVO_RC_PWM_US)
#error "gait_player.h drives RC servos: export gait.h with --servo-preset rc_pwm_us (or q15 / qN); Dynamixel and Kondo servos take positions over their serial bus"
#endif
#else
/* Timer ticks per LSB of the table, times 65536: 2000 us / pi rad * ZMPWALK_RAD_PER_LSB. */
#define GP_TICKS_PER_LSB_Q16 ((int32_t)(2000.0 / 3.14159265358979 * ZMPWALK_RAD_PER_LSB * GP_TICKS_PER_US * 65536.0 + 0.5))
#endif

/* The row strobe: OC1B, toggled by Timer1 at each row. */
#if defined(__AVR_ATmega328P__)
#define GP_STROBE_DDR DDRB
#define GP_STROBE_BIT _BV(PB2)
#elif defined(__AVR_ATmega2560__)
#define GP_STROBE_DDR DDRB
#define GP_STROBE_BIT _BV(PB6)
#else
#error "gait_player.h: made for the ATmega328P and the ATmega2560"
#endif

/* A servo: its pin as output register and bit mask, its trim [us] and sign (+1, or -1 for a
 * servo mounted the other way). */
struct gait_servo {
    volatile uint8_t *port;
    uint8_t bit;
    int16_t trim_us;
    int8_t sign;
};

/* An edge is `*off &= ~off_bit; *on |= on_bit`. Slot 0 has no pulse to end and slot GP_SERVOS
 * (the gap) none to start: they write GPIOR0, a spare register, so that every slot runs the same
 * instructions. */
struct gp_edge {
    volatile uint8_t *off;
    volatile uint8_t *on;
    uint8_t off_bit;
    uint8_t on_bit;
};
static struct gp_edge gp_edges[GP_SERVOS + 1];
static int16_t gp_trim_ticks[GP_SERVOS];
static uint8_t gp_reversed[GP_SERVOS];

/* Two rows as pulse widths [ticks], the earlier one at walk time t [ticks]. The row clock fills
 * the buffer not in use and then flips `gp_active`, so the frame never reads a half-written one. */
struct gp_rows {
    uint32_t t;
    uint16_t lo[GP_SERVOS];
    uint16_t hi[GP_SERVOS];
};
static struct gp_rows gp_rows[2];
static volatile uint8_t gp_active;

static volatile uint16_t gp_rows_done; /* rows the row clock has passed */
static uint16_t gp_pulse[GP_SERVOS + 1]; /* this frame's widths, then its gap [ticks] */
static uint8_t gp_slot;                  /* servo whose pulse is going out; GP_SERVOS: the gap */
static uint16_t gp_edge_at;              /* timer count of the next edge */
static uint32_t gp_frame_t;              /* walk time of this frame's start [ticks] */

/* The pulse width of a table value [ticks]. */
static uint16_t gp_pulse_ticks(uint8_t j, int32_t value)
{
#if defined(ZMPWALK_FORMAT_SERVO)
    int32_t from_centre = (value - 1500) * GP_TICKS_PER_US;
#else
    int32_t from_centre = (value * GP_TICKS_PER_LSB_Q16 + 32768) >> 16;
#endif
    int32_t ticks = GP_CENTRE_TICKS + gp_trim_ticks[j] + (gp_reversed[j] ? -from_centre : from_centre);
    if (ticks < GP_MIN_TICKS) {
        ticks = GP_MIN_TICKS;
    }
    if (ticks > GP_MAX_TICKS) {
        ticks = GP_MAX_TICKS;
    }
    return (uint16_t)ticks;
}

/* Fills `r` with rows k and k + 1 (row k again for the last one); with `played` (row k's codes
 * from GAIT_PLAYER_ROW), row k as played and row k + 1 moved by as much. */
static void gp_read_rows(struct gp_rows *r, uint16_t k, const int16_t *played)
{
    uint16_t k1 = k + 1 < ZMPWALK_SAMPLES ? k + 1 : k;
    uint8_t j;
    r->t = (uint32_t)k * GP_ROW_TICKS;
    for (j = 0; j < GP_SERVOS; j++) {
        int32_t lo = ZMPWALK_READ(k, j);
        int32_t hi = ZMPWALK_READ(k1, j);
        if (played) {
            hi += played[j] - lo;
            lo = played[j];
        }
        r->lo[j] = gp_pulse_ticks(j, lo);
        r->hi[j] = gp_pulse_ticks(j, hi);
    }
}

#if defined(GAIT_PLAYER_ROW) && defined(ZMPWALK_DUMP)
/* The last rows as played, for the dump, which runs behind the row clock in the main loop. */
#define GP_PLAYED_ROWS 8
static int16_t gp_played[GP_PLAYED_ROWS][GP_SERVOS];
#endif

/* The row clock. */
ISR(TIMER1_COMPB_vect, ISR_NOBLOCK)
{
    uint16_t k = gp_rows_done;
#if defined(GAIT_PLAYER_ROW)
    int16_t played[GP_SERVOS];
    GAIT_PLAYER_ROW(k, played);
    gp_read_rows(&gp_rows[!gp_active], k, played);
#if defined(ZMPWALK_DUMP)
    {
        uint8_t j;
        for (j = 0; j < GP_SERVOS; j++) {
            gp_played[k % GP_PLAYED_ROWS][j] = played[j];
        }
    }
#endif
#else
    gp_read_rows(&gp_rows[!gp_active], k, 0);
#endif
    gp_active = !gp_active;
    ATOMIC_BLOCK(ATOMIC_FORCEON)
    {
        if (k + 1 < ZMPWALK_SAMPLES) {
            OCR1B += (uint16_t)GP_ROW_TICKS;
        } else {
            TIMSK1 &= (uint8_t)~_BV(OCIE1B); /* the last row: hold it */
            TCCR1A = 0;                      /* and leave the strobe */
        }
        gp_rows_done = k + 1;
    }
}

/* This frame's ten widths, interpolated at walk time `gp_frame_t`, and its gap. */
static void gp_frame_pulses(void)
{
    const struct gp_rows *r = &gp_rows[gp_active];
    uint32_t phase = gp_frame_t - r->t;
    uint32_t f16 = phase >= GP_ROW_TICKS ? 65536UL : (phase << 16) / GP_ROW_TICKS;
    uint16_t sum = 0;
    uint8_t j;
    for (j = 0; j < GP_SERVOS; j++) {
        int32_t step = (int32_t)r->hi[j] - (int32_t)r->lo[j];
        gp_pulse[j] = (uint16_t)((int32_t)r->lo[j] + ((step * (int32_t)f16 + 32768) >> 16));
        sum += gp_pulse[j];
    }
    gp_pulse[GP_SERVOS] = sum + GP_GAP_TICKS > GP_FRAME_TICKS ? GP_GAP_TICKS : GP_FRAME_TICKS - sum;
}

/* The servo frame: waits for the edge's count, ends the pulse of the last slot and starts the
 * next one. */
ISR(TIMER1_COMPA_vect)
{
    const struct gp_edge *e = &gp_edges[gp_slot];
    volatile uint8_t *off = e->off, *on = e->on;
    uint8_t off_bit = e->off_bit, on_bit = e->on_bit;
    uint8_t at = (uint8_t)gp_edge_at;
    /* The low byte is enough: the edge is less than 128 ticks away. */
    while ((int8_t)(uint8_t)(TCNT1L - at) < 0) {
    }
    *off &= (uint8_t)~off_bit;
    *on |= on_bit;
    if (gp_slot == 0) {
        gp_frame_pulses();
    }
    gp_frame_t += gp_pulse[gp_slot];
    gp_edge_at += gp_pulse[gp_slot];
    OCR1A = gp_edge_at - GP_LEAD_TICKS;
    gp_slot = gp_slot == GP_SERVOS ? 0 : gp_slot + 1;
}

/* Starts the playback: row 0 and frame 0 1 ms from now, then on its own from the interrupts. */
static void gait_player_start(const struct gait_servo servo[GP_SERVOS])
{
    uint8_t j;
    for (j = 0; j <= GP_SERVOS; j++) {
        gp_edges[j].off = j > 0 ? servo[j - 1].port : &GPIOR0;
        gp_edges[j].off_bit = j > 0 ? servo[j - 1].bit : 0;
        gp_edges[j].on = j < GP_SERVOS ? servo[j].port : &GPIOR0;
        gp_edges[j].on_bit = j < GP_SERVOS ? servo[j].bit : 0;
    }
    for (j = 0; j < GP_SERVOS; j++) {
        gp_trim_ticks[j] = (int16_t)(servo[j].trim_us * GP_TICKS_PER_US);
        gp_reversed[j] = servo[j].sign < 0;
    }
    gp_read_rows(&gp_rows[0], 0, 0); /* frame 0's: the row clock replaces it at row 0 */
    GP_STROBE_DDR |= GP_STROBE_BIT;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
    {
        /* Timer1: normal mode (the Arduino core sets it up for analogWrite), F_CPU / 8, OC1B
         * toggled at each row; row 0 and frame 0 together. */
        TCCR1B = 0;
        TCCR1A = _BV(COM1B0);
        TCNT1 = 0;
        gp_edge_at = GP_START_TICKS;
        OCR1A = GP_START_TICKS - GP_LEAD_TICKS;
        OCR1B = GP_START_TICKS;
        TIFR1 = _BV(OCF1A) | _BV(OCF1B);
        TIMSK1 = _BV(OCIE1A) | _BV(OCIE1B);
        TCCR1B = _BV(CS11);
    }
}

#if defined(ZMPWALK_DUMP)
static void gp_put_str(void (*put)(char), const char *s)
{
    while (*s) {
        put(*s++);
    }
}

static void gp_put_int(void (*put)(char), int32_t v)
{
    char digits[5];
    uint8_t n = 0;
    uint16_t u = (uint16_t)(v < 0 ? -v : v); /* |v| <= 65535 here */
    if (v < 0) {
        put('-');
    }
    do {
        digits[n++] = (char)('0' + u % 10);
        u /= 10;
    } while (u);
    while (n) {
        put(digits[--n]);
    }
}

/* Sends the lines not sent yet: the header, then "row k v0 ... v9" for each row the row clock
 * has passed, then "end". */
static void gait_player_dump(void (*put)(char))
{
    static uint16_t line; /* 0: the header; k + 1: row k; ZMPWALK_SAMPLES + 1: "end" */
    uint16_t done;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
    {
        done = gp_rows_done;
    }
    if (line == 0) {
        gp_put_str(put, "zmpwalk ");
        gp_put_int(put, ZMPWALK_SAMPLES);
        gp_put_str(put, " rows every ");
        gp_put_int(put, ZMPWALK_PERIOD_US);
        gp_put_str(put, " us\n");
        line = 1;
    }
    for (; line <= done; line++) {
        uint16_t k = line - 1;
        uint8_t j;
        gp_put_str(put, "row ");
        gp_put_int(put, k);
        for (j = 0; j < GP_SERVOS; j++) {
            put(' ');
#if defined(GAIT_PLAYER_ROW)
            gp_put_int(put, gp_played[k % GP_PLAYED_ROWS][j]);
#else
            gp_put_int(put, ZMPWALK_READ(k, j));
#endif
        }
        put('\n');
        if (k + 1 == ZMPWALK_SAMPLES) {
            gp_put_str(put, "end\n");
        }
    }
}
#endif

#endif
