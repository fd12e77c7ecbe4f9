/*
 * zmpwalk_play.c: plays a zmpwalk gait.h back on an ATmega328P (Arduino Uno) or an ATmega2560
 * (Arduino Mega 2560) with ten RC servos, or twelve for a gait.h of a robot with hip yaw. Plain avr-gcc and avr-libc; build with the Makefile
 * beside this file (`make MCU=atmega328p`, `make flash`).
 *
 * The playback (Timer1: the row clock every ZMPWALK_PERIOD_US, 20 ms servo frames interpolated
 * between rows, the last row held) is gait_player.h, shared with the Arduino sketch and taken
 * from its folder, examples/firmware/arduino/zmpwalk_servo. This file gives it the pins and the
 * per-joint trim and sign table below, and sleeps between interrupts.
 *
 * Build with -DZMPWALK_DUMP (make DUMP=1) to send "row k v0 ... v9" (the values as ZMPWALK_READ
 * reads them) on the UART at 1000000 baud for each row, "end" after the last one.
 *
 * Pins (Arduino numbers; ZMPWALK_J_* order: r_hip_roll, r_hip_pitch, r_knee, r_ankle_pitch,
 * r_ankle_roll, l_hip_roll, l_hip_pitch, l_knee, l_ankle_pitch, l_ankle_roll):
 *   Uno   servos on 2 ... 9, 11, 12 (PD2-PD7, PB0, PB1, PB3, PB4), row strobe on 10 (OC1B), TX on 1
 *   Mega  servos on 22 ... 31 (PA0-PA7, PC7, PC6), row strobe on 12 (OC1B), TX0 on 1
 * With hip yaw (ZMPWALK_JOINT_COUNT 12) r_hip_yaw and l_hip_yaw come first in each leg, on
 *   Uno   A0 and A1 (PC0, PC1)
 *   Mega  32 and 33 (PC5, PC4)
 */
#include <avr/io.h>
#include <avr/sleep.h>

#include "gait.h"
#include "gait_player.h"

/* Per joint, in ZMPWALK_J_* order: the pin (output register and bit), the trim [us] (pulse
 * width at angle 0 minus 1500 us: the horn's assembly offset) and the sign (+1, or -1 for a
 * servo mounted the other way). */
#if ZMPWALK_JOINT_COUNT == 12
#define HIP_YAW(port, bit, name) {&port, _BV(bit), 0, +1}, /* name */
#elif ZMPWALK_JOINT_COUNT == 10
#define HIP_YAW(port, bit, name)
#else
#error "zmpwalk_play: pins are mapped for 10 joints, or 12 with the hip yaws"
#endif
static const struct gait_servo servo[ZMPWALK_JOINT_COUNT] = {
#if defined(__AVR_ATmega328P__)
    HIP_YAW(PORTC, 0, r_hip_yaw pin A0)
    {&PORTD, _BV(2), 0, +1}, /* r_hip_roll,    pin 2 */
    {&PORTD, _BV(3), 0, +1}, /* r_hip_pitch,   pin 3 */
    {&PORTD, _BV(4), 0, +1}, /* r_knee,        pin 4 */
    {&PORTD, _BV(5), 0, +1}, /* r_ankle_pitch, pin 5 */
    {&PORTD, _BV(6), 0, +1}, /* r_ankle_roll,  pin 6 */
    HIP_YAW(PORTC, 1, l_hip_yaw pin A1)
    {&PORTD, _BV(7), 0, +1}, /* l_hip_roll,    pin 7 */
    {&PORTB, _BV(0), 0, +1}, /* l_hip_pitch,   pin 8 */
    {&PORTB, _BV(1), 0, +1}, /* l_knee,        pin 9 */
    {&PORTB, _BV(3), 0, +1}, /* l_ankle_pitch, pin 11 */
    {&PORTB, _BV(4), 0, +1}, /* l_ankle_roll,  pin 12 */
#elif defined(__AVR_ATmega2560__)
    HIP_YAW(PORTC, 5, r_hip_yaw pin 32)
    {&PORTA, _BV(0), 0, +1}, /* r_hip_roll,    pin 22 */
    {&PORTA, _BV(1), 0, +1}, /* r_hip_pitch,   pin 23 */
    {&PORTA, _BV(2), 0, +1}, /* r_knee,        pin 24 */
    {&PORTA, _BV(3), 0, +1}, /* r_ankle_pitch, pin 25 */
    {&PORTA, _BV(4), 0, +1}, /* r_ankle_roll,  pin 26 */
    HIP_YAW(PORTC, 4, l_hip_yaw pin 33)
    {&PORTA, _BV(5), 0, +1}, /* l_hip_roll,    pin 27 */
    {&PORTA, _BV(6), 0, +1}, /* l_hip_pitch,   pin 28 */
    {&PORTA, _BV(7), 0, +1}, /* l_knee,        pin 29 */
    {&PORTC, _BV(7), 0, +1}, /* l_ankle_pitch, pin 30 */
    {&PORTC, _BV(6), 0, +1}, /* l_ankle_roll,  pin 31 */
#else
#error "zmpwalk_play: pins are mapped for the ATmega328P and the ATmega2560"
#endif
};

static void pins_out(void)
{
#if defined(__AVR_ATmega328P__)
    DDRD |= 0xFC;
    DDRB |= 0x1B;
    if (ZMPWALK_JOINT_COUNT == 12) {
        DDRC |= 0x03;
    }
#else
    DDRA = 0xFF;
    DDRC |= ZMPWALK_JOINT_COUNT == 12 ? 0xF0 : 0xC0;
#endif
}

#if defined(ZMPWALK_DUMP)
#define BAUD 1000000
#include <util/setbaud.h>

static void uart_init(void)
{
    UBRR0H = UBRRH_VALUE;
    UBRR0L = UBRRL_VALUE;
#if USE_2X
    UCSR0A |= _BV(U2X0);
#else
    UCSR0A &= (uint8_t)~_BV(U2X0);
#endif
    UCSR0B = _BV(TXEN0);
    UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);
}

static void uart_put(char c)
{
    while (!(UCSR0A & _BV(UDRE0))) {
    }
    UDR0 = (uint8_t)c;
}
#endif

int main(void)
{
    pins_out();
#if defined(ZMPWALK_DUMP)
    uart_init();
#endif
    gait_player_start(servo);
    set_sleep_mode(SLEEP_MODE_IDLE);
    sei();
    for (;;) {
#if defined(ZMPWALK_DUMP)
        gait_player_dump(uart_put);
#endif
        sleep_mode(); /* until the next interrupt: at most one servo pulse away */
    }
}
