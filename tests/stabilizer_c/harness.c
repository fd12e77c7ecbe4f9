/* The equivalence test's harness (tests/stabilizer_c.rs, crate/physics/tests/stabilizer_c.rs):
   gait.h and stabilizer.h of one plan, steps read from stdin, one line each,
       row gyro_x gyro_y gyro_z accel_x accel_y accel_z
   (a negative row starts a new walk: zmpwalk_stabilizer_init), the codes of each step written
   to stdout, one line each, in gait.h's joint order. */
#include <stdio.h>

#include "gait.h"
#include "stabilizer.h"

int main(void)
{
    struct zmpwalk_stabilizer s;
    struct zmpwalk_imu imu;
    int16_t out[ZMPWALK_JOINT_COUNT];
    long row;
    int v[6], i;
    zmpwalk_stabilizer_init(&s);
    while (scanf("%ld %d %d %d %d %d %d", &row, &v[0], &v[1], &v[2], &v[3], &v[4], &v[5]) == 7) {
        if (row < 0) {
            zmpwalk_stabilizer_init(&s);
            continue;
        }
        for (i = 0; i < 3; i++) {
            imu.gyro[i] = (int16_t)v[i];
            imu.accel[i] = (int16_t)v[3 + i];
        }
        zmpwalk_stabilizer_step(&s, (uint16_t)row, &imu, out);
        for (i = 0; i < ZMPWALK_JOINT_COUNT; i++) {
            printf(i + 1 < ZMPWALK_JOINT_COUNT ? "%d " : "%d\n", out[i]);
        }
    }
    return 0;
}
