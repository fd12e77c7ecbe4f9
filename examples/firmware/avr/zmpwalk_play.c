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
 * Build with -DZMPWALK_STABILIZER (make STABILIZER=1, stabilizer.h beside gait.h) for IMU
 * feedback: at each row the row clock reads an MPU-6050 on the I2C bus (TWI at 400 kHz, address
 * 0x68 with AD0 low, the breakout's pull-ups on SDA and SCL) and zmpwalk_stabilizer_step
 * corrects the row before it goes to the servos (the dump then sends the corrected rows, and
 * "imu errors N" after "end"). The read waits a bounded time for the bus: a read that fails (no
 * answer, a NACK, a bus held low) plays its row as the table has it, leaves the stabilizer's
 * state as it was and is counted. The probe pin is high while a row is read and corrected, to
 * time it on a scope.
 *
 * Pins (Arduino numbers; ZMPWALK_J_* order: r_hip_roll, r_hip_pitch, r_knee, r_ankle_pitch,
 * r_ankle_roll, l_hip_roll, l_hip_pitch, l_knee, l_ankle_pitch, l_ankle_roll):
 *   Uno   servos on 2 ... 9, 11, 12 (PD2-PD7, PB0, PB1, PB3, PB4), row strobe on 10 (OC1B), TX on 1
 *   Mega  servos on 22 ... 31 (PA0-PA7, PC7, PC6), row strobe on 12 (OC1B), TX0 on 1
 * With the stabilizer, the MPU-6050 and the probe pin on
 *   Uno   SDA A4, SCL A5 (PC4, PC5), probe A2 (PC2)
 *   Mega  SDA 20, SCL 21 (PD1, PD0), probe 34 (PC3)
 * With hip yaw (ZMPWALK_JOINT_COUNT 12) r_hip_yaw and l_hip_yaw come first in each leg, on
 *   Uno   A0 and A1 (PC0, PC1)
 *   Mega  32 and 33 (PC5, PC4)
 */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>

#include "gait.h"

#if defined(ZMPWALK_STABILIZER)
#include <util/twi.h>

#include "stabilizer.h"

/* The probe pin: PC2 on the Uno, PC3 on the Mega (free of servos with or without hip yaw). */
#if defined(__AVR_ATmega328P__)
#define PROBE_BIT _BV(2)
#else
#define PROBE_BIT _BV(3)
#endif

/* The MPU-6050's address and registers (register map, revision 4.2). */
#define MPU_ADDRESS 0x68
#define MPU_GYRO_CONFIG 0x1B  /* FS_SEL in bits 4:3: 0, +-250 deg/s, 131 LSB per deg/s */
#define MPU_ACCEL_CONFIG 0x1C /* AFS_SEL in bits 4:3: 0, +-2 g, 16384 LSB per g */
#define MPU_ACCEL_XOUT_H 0x3B /* then accel y, z, temperature, gyro x, y, z: 14 bytes */
#define MPU_PWR_MGMT_1 0x6B   /* 0: awake (it powers up asleep), internal oscillator */
#define MPU_SAMPLE_BYTES 14

/* A byte on the bus is nine SCL periods. The wait for one is bounded by several times that
 * (each turn of the loop takes a few cycles): long enough for any byte, short enough that a
 * dead bus costs a small part of a row, once per row since a failed read stops there. */
#define TWI_WAIT_LOOPS ((uint16_t)(F_CPU / 20000UL))

static struct zmpwalk_stabilizer stabilizer;
static uint16_t imu_errors; /* reads and writes that failed */
static volatile uint8_t twi_done;

/* The end of a TWI action: TWINT stays set (the next action clears it), the interrupt is
 * switched off and the waiting code told. TWINT is written 0 here, which leaves it as it is. */
ISR(TWI_vect)
{
    TWCR = (uint8_t)(TWCR & ~(_BV(TWIE) | _BV(TWINT)));
    twi_done = 1;
}

/* Starts the TWI action `twcr` (START, STOP, a byte, with or without ACK) and waits for its
 * end; the status (TW_* of util/twi.h), or 0 if the bus did not answer in time. The end is
 * taken from the TWI interrupt rather than by polling TWINT: simavr (1.6) leaves TWINT set when
 * it is written 1 and sets the status later, so a poll would read the last action's status.
 * Interrupts are on here (the row clock's interrupt lets them in). */
static uint8_t twi(uint8_t twcr)
{
    uint16_t n = TWI_WAIT_LOOPS;
    twi_done = 0;
    TWCR = twcr | _BV(TWINT) | _BV(TWEN) | _BV(TWIE);
    while (!twi_done) {
        if (--n == 0) {
            return 0;
        }
    }
    return TW_STATUS;
}

static uint8_t twi_byte(uint8_t byte)
{
    TWDR = byte;
    return twi(0);
}

/* Ends a transaction: a STOP, or after a failure the TWI switched off, which frees the lines
 * and drops whatever state it was in (the next START switches it on again). A part left
 * driving SDA in the middle of a byte keeps the bus busy until it lets go: the reads until
 * then fail, each after one bounded wait. */
static void twi_end(uint8_t ok)
{
    uint16_t n = TWI_WAIT_LOOPS;
    if (!ok) {
        TWCR = 0;
        imu_errors++;
        return;
    }
    TWCR = _BV(TWINT) | _BV(TWEN) | _BV(TWSTO);
    while ((TWCR & _BV(TWSTO)) && --n) {
    }
}

/* START (or a repeated START) and the address with the direction bit; whether the MPU-6050
 * answered. Writing, an acknowledged address is TW_MT_SLA_ACK; simavr (1.6) reports it as a
 * data byte's, TW_MT_DATA_ACK, which the TWI never gives after an address: both are taken. */
static uint8_t mpu_address(uint8_t rw)
{
    uint8_t start = twi(_BV(TWSTA)), ack;
    if (start != TW_START && start != TW_REP_START) {
        return 0;
    }
    ack = twi_byte((uint8_t)(MPU_ADDRESS << 1 | rw));
    return rw == TW_READ ? ack == TW_MR_SLA_ACK : ack == TW_MT_SLA_ACK || ack == TW_MT_DATA_ACK;
}

static void mpu_write(uint8_t reg, uint8_t value)
{
    twi_end(mpu_address(TW_WRITE) && twi_byte(reg) == TW_MT_DATA_ACK && twi_byte(value) == TW_MT_DATA_ACK);
}

/* Reads the 14 bytes from ACCEL_XOUT_H in one burst (one sample: the registers stay together
 * during a burst), big-endian, into `imu`; whether it worked. */
static uint8_t mpu_read(struct zmpwalk_imu *imu)
{
    uint8_t b[MPU_SAMPLE_BYTES], i, ok;
    ok = mpu_address(TW_WRITE) && twi_byte(MPU_ACCEL_XOUT_H) == TW_MT_DATA_ACK && mpu_address(TW_READ);
    for (i = 0; ok && i < MPU_SAMPLE_BYTES; i++) {
        uint8_t last = i + 1 == MPU_SAMPLE_BYTES;
        ok = twi(last ? 0 : _BV(TWEA)) == (last ? TW_MR_DATA_NACK : TW_MR_DATA_ACK);
        b[i] = TWDR;
    }
    twi_end(ok);
    if (!ok) {
        return 0;
    }
    for (i = 0; i < 3; i++) {
        imu->accel[i] = (int16_t)((uint16_t)b[2 * i] << 8 | b[2 * i + 1]);
        imu->gyro[i] = (int16_t)((uint16_t)b[8 + 2 * i] << 8 | b[8 + 2 * i + 1]); /* after temp */
    }
    return 1;
}

static void mpu_init(void)
{
    TWSR = 0;                                   /* prescaler 1 */
    TWBR = (uint8_t)((F_CPU / 400000UL - 16) / 2); /* SCL = F_CPU / (16 + 2 TWBR) */
    mpu_write(MPU_PWR_MGMT_1, 0);
    mpu_write(MPU_GYRO_CONFIG, 0);
    mpu_write(MPU_ACCEL_CONFIG, 0);
    zmpwalk_stabilizer_init(&stabilizer);
    DDRC |= PROBE_BIT;
}

/* GAIT_PLAYER_ROW: row k corrected from a fresh sample. A read that failed repeats the last good
 * sample, so that the stabilizer keeps its place in the table (its step timing may have played
 * ahead of k) rather than jumping back to row k; before any good sample, the table's row. */
static void stabilized_row(uint16_t k, int16_t codes[ZMPWALK_JOINT_COUNT])
{
    static struct zmpwalk_imu last;
    static uint8_t have_last;
    struct zmpwalk_imu imu;
    uint8_t j;
    PORTC |= PROBE_BIT;
    if (mpu_read(&imu)) {
        last = imu;
        have_last = 1;
    }
    if (have_last) {
        zmpwalk_stabilizer_step(&stabilizer, k, &last, codes);
    } else {
        for (j = 0; j < ZMPWALK_JOINT_COUNT; j++) {
            codes[j] = ZMPWALK_READ(k, j);
        }
    }
    PORTC &= (uint8_t)~PROBE_BIT;
}
#define GAIT_PLAYER_ROW stabilized_row
#endif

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

#if defined(ZMPWALK_DUMP) && defined(ZMPWALK_STABILIZER)
/* "imu errors N" once, after the dump's "end". */
static void dump_imu_errors(void)
{
    static uint8_t sent;
    uint16_t done, errors;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
    {
        done = gp_rows_done;
        errors = imu_errors;
    }
    if (!sent && done == ZMPWALK_SAMPLES) {
        gp_put_str(uart_put, "imu errors ");
        gp_put_int(uart_put, errors);
        uart_put('\n');
        sent = 1;
    }
}
#endif

int main(void)
{
    pins_out();
#if defined(ZMPWALK_DUMP)
    uart_init();
#endif
    sei();
#if defined(ZMPWALK_STABILIZER)
    mpu_init(); /* with interrupts on: the TWI's end is its interrupt */
#endif
    gait_player_start(servo);
    set_sleep_mode(SLEEP_MODE_IDLE);
    for (;;) {
#if defined(ZMPWALK_DUMP)
        gait_player_dump(uart_put);
#if defined(ZMPWALK_STABILIZER)
        dump_imu_errors();
#endif
#endif
        sleep_mode(); /* until the next interrupt: at most one servo pulse away */
    }
}
