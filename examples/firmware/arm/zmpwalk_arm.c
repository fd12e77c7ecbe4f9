/*
 * zmpwalk_arm.c: reads a zmpwalk gait.h on an ARM Cortex-M (the plain-const branch: the table
 * is `static const`, so it stays in flash) and prints every row, "row k v0 ... v9", then "end",
 * over semihosting. Built for the LM3S6965 (Cortex-M3, 256 KB flash) that qemu-system-arm
 * emulates; see the Makefile. On a real board, replace the printing with your servo output.
 *
 * Built with -DZMPWALK_STABILIZER (make STABILIZER=1 IMU=FILE, stabilizer.h beside gait.h) it
 * prints each row as zmpwalk_stabilizer_step corrects it, then "imu errors N" after "end". qemu
 * has no IMU, so the readings come from the file ZMPWALK_IMU_TRACE over semihosting, one line a
 * row: "gyro_x gyro_y gyro_z accel_x accel_y accel_z" (an MPU-6050's raw counts); any other line
 * is a read that failed, which repeats the last good reading (as the AVR example does on a bus
 * error; before any, the table's row).
 */
#include <stdio.h>
#include <stdlib.h>

#include "gait.h"

#if defined(ZMPWALK_STABILIZER)
#include "stabilizer.h"

/* The next reading of the trace into `imu`; whether the line held one. */
static int imu_read(FILE *trace, struct zmpwalk_imu *imu)
{
    char line[128];
    int v[6], i;
    if (!fgets(line, sizeof line, trace) ||
        sscanf(line, "%d %d %d %d %d %d", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5]) != 6) {
        return 0;
    }
    for (i = 0; i < 3; i++) {
        imu->gyro[i] = (int16_t)v[i];
        imu->accel[i] = (int16_t)v[3 + i];
    }
    return 1;
}
#endif

extern void initialise_monitor_handles(void);

int main(void)
{
    long k;
    int j;
    int16_t row[ZMPWALK_JOINT_COUNT];
#if defined(ZMPWALK_STABILIZER)
    static struct zmpwalk_stabilizer stabilizer;
    struct zmpwalk_imu imu = {{0, 0, 0}, {0, 0, 0}}, sample;
    int have_imu = 0;
    long errors = 0;
    FILE *trace;
#endif
    initialise_monitor_handles();
#if defined(ZMPWALK_STABILIZER)
    trace = fopen(ZMPWALK_IMU_TRACE, "r");
    if (!trace) {
        printf("cannot read the IMU trace %s\n", ZMPWALK_IMU_TRACE);
        return 1;
    }
    zmpwalk_stabilizer_init(&stabilizer);
#endif
    printf("zmpwalk %d rows every %d us\n", ZMPWALK_SAMPLES, ZMPWALK_PERIOD_US);
    for (k = 0; k < ZMPWALK_SAMPLES; k++) {
        for (j = 0; j < ZMPWALK_JOINT_COUNT; j++) {
            row[j] = (int16_t)ZMPWALK_READ(k, j);
        }
#if defined(ZMPWALK_STABILIZER)
        /* A failed read repeats the last good sample (the AVR example does the same). */
        if (imu_read(trace, &sample)) {
            imu = sample;
            have_imu = 1;
        } else {
            errors++;
        }
        if (have_imu) {
            zmpwalk_stabilizer_step(&stabilizer, (uint16_t)k, &imu, row);
        }
#endif
        printf("row %ld", k);
        for (j = 0; j < ZMPWALK_JOINT_COUNT; j++) {
            printf(" %d", (int)row[j]);
        }
        printf("\n");
    }
    printf("end\n");
#if defined(ZMPWALK_STABILIZER)
    printf("imu errors %ld\n", errors);
#endif
    return 0;
}

/* Start-up: the vector table (initial stack, reset), .data copied from flash, .bss zeroed. */
extern unsigned long _etext, _sdata, _edata, _sbss, _ebss, _estack;

void reset_handler(void)
{
    unsigned long *src = &_etext, *dst = &_sdata;
    while (dst < &_edata) {
        *dst++ = *src++;
    }
    for (dst = &_sbss; dst < &_ebss; dst++) {
        *dst = 0;
    }
    exit(main());
}

__attribute__((section(".vectors"), used)) static void (*const vectors[2])(void) = {
    (void (*)(void))&_estack,
    reset_handler,
};
