/*
 * trace.c: runs an AVR program in simavr (libsimavr) for a given simulated time and prints
 * what a logic analyser and a serial terminal would see, stamped with the CPU cycle:
 *
 *   pin CYCLE PORT BIT LEVEL     every change of an output pin, e.g. "pin 16042 D 2 1"
 *   uart CYCLE TEXT              every line sent on UART0 (stamped when its newline is sent)
 *   end CYCLE STATE              when the run stops (STATE: simavr's cpu state number)
 *
 * With an IMU trace, an MPU-6050 (I2C address 0x68) is on the TWI bus. Its registers are written
 * and read as on the part (the first byte of a write sets the register pointer, which each byte
 * moves on by one); each time the firmware points at ACCEL_XOUT_H (0x3B), where a sample's read
 * starts, the next line of the trace becomes the sample in 0x3B ... 0x48 (big-endian, the
 * temperature zero). A line is "gyro_x gyro_y gyro_z accel_x accel_y accel_z" (counts), or "nack":
 * the part does not acknowledge that register pointer, a failed read for the firmware.
 *
 *   mpu CYCLE write REG VALUE    a register written (REG and VALUE in hex)
 *   mpu CYCLE sample N           the trace's line N loaded (from 0)
 *   mpu CYCLE nack N             line N is "nack": the pointer refused
 *
 * Usage: trace MCU F_CPU PROGRAM.elf SECONDS [IMU_TRACE]. Built and run by tests/mcu.rs.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <simavr/avr_ioport.h>
#include <simavr/avr_twi.h>
#include <simavr/avr_uart.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>

static avr_t *avr;

struct pin {
    char port;
    int bit;
};

static void on_pin(struct avr_irq_t *irq, uint32_t value, void *param)
{
    const struct pin *p = param;
    (void)irq;
    printf("pin %llu %c %d %u\n", (unsigned long long)avr->cycle, p->port, p->bit, value & 1);
}

static char line[4096];
static size_t line_len;

static void on_uart(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    (void)param;
    if (value == '\n' || line_len + 1 == sizeof line) {
        line[line_len] = 0;
        printf("uart %llu %s\n", (unsigned long long)avr->cycle, line);
        line_len = 0;
    } else {
        line[line_len++] = (char)value;
    }
}

#define MPU_ADDRESS 0x68
#define MPU_ACCEL_XOUT_H 0x3B

static struct mpu {
    avr_irq_t *irq;       /* TWI_IRQ_INPUT: to the AVR; TWI_IRQ_OUTPUT: from it */
    FILE *trace;
    unsigned line;        /* the trace's next line */
    int selected;         /* addressed since the last START */
    unsigned written;     /* bytes written since the START */
    uint8_t pointer;
    uint8_t reg[128];
} mpu;

static void mpu_reply(uint8_t msg, uint8_t addr, uint8_t data)
{
    avr_raise_irq(mpu.irq + TWI_IRQ_INPUT, avr_twi_irq_msg(msg, addr, data));
}

/* The next line of the trace into the sample registers; 0 for "nack" (or the trace's end). */
static int mpu_sample(void)
{
    int v[6], i;
    char word[8];
    unsigned n = mpu.line++;
    if (fscanf(mpu.trace, "%d %d %d %d %d %d", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5]) != 6) {
        if (fscanf(mpu.trace, "%7s", word) != 1 || strcmp(word, "nack") != 0) {
            fprintf(stderr, "trace: IMU trace line %u is neither six counts nor nack\n", n);
            exit(2);
        }
        printf("mpu %llu nack %u\n", (unsigned long long)avr->cycle, n);
        return 0;
    }
    for (i = 0; i < 3; i++) {
        /* accel x, y, z at 0x3B, the temperature at 0x41, gyro x, y, z at 0x43 */
        uint16_t a = (uint16_t)(int16_t)v[3 + i], g = (uint16_t)(int16_t)v[i];
        mpu.reg[MPU_ACCEL_XOUT_H + 2 * i] = (uint8_t)(a >> 8);
        mpu.reg[MPU_ACCEL_XOUT_H + 2 * i + 1] = (uint8_t)a;
        mpu.reg[MPU_ACCEL_XOUT_H + 8 + 2 * i] = (uint8_t)(g >> 8);
        mpu.reg[MPU_ACCEL_XOUT_H + 8 + 2 * i + 1] = (uint8_t)g;
    }
    printf("mpu %llu sample %u\n", (unsigned long long)avr->cycle, n);
    return 1;
}

/* A TWI message from the AVR (simavr's avr_twi_msg_t: START with the address byte, a byte
 * written, a byte to read, STOP). */
static void on_twi(struct avr_irq_t *irq, uint32_t value, void *param)
{
    avr_twi_msg_irq_t v;
    (void)irq;
    (void)param;
    v.u.v = value;
    if (v.u.twi.msg & TWI_COND_STOP) {
        mpu.selected = 0;
    }
    if (v.u.twi.msg & TWI_COND_START) {
        mpu.selected = v.u.twi.addr >> 1 == MPU_ADDRESS;
        mpu.written = 0;
        if (mpu.selected) {
            mpu_reply(TWI_COND_ACK, v.u.twi.addr, 1);
        }
    }
    if (!mpu.selected) {
        return;
    }
    if (v.u.twi.msg & TWI_COND_WRITE) {
        if (mpu.written++ == 0) {
            mpu.pointer = v.u.twi.data & 0x7F;
            if (mpu.pointer == MPU_ACCEL_XOUT_H && !mpu_sample()) {
                return;
            }
        } else {
            printf("mpu %llu write %02x %02x\n", (unsigned long long)avr->cycle, mpu.pointer, v.u.twi.data);
            mpu.reg[mpu.pointer] = v.u.twi.data;
            mpu.pointer = (mpu.pointer + 1) & 0x7F;
        }
        mpu_reply(TWI_COND_ACK, v.u.twi.addr, 1);
    }
    if (v.u.twi.msg & TWI_COND_READ) {
        mpu_reply(TWI_COND_READ, v.u.twi.addr, mpu.reg[mpu.pointer]);
        mpu.pointer = (mpu.pointer + 1) & 0x7F;
    }
}

/* simavr's own messages go to stderr, out of the way of the trace. */
static void to_stderr(avr_t *a, const int level, const char *format, va_list ap)
{
    (void)a;
    if (level <= LOG_ERROR) {
        vfprintf(stderr, format, ap);
    }
}

/* simavr's default sleeps in real time while the AVR sleeps; here time is only simulated. */
static void no_sleep(avr_t *a, avr_cycle_count_t how_long)
{
    (void)a;
    (void)how_long;
}

int main(int argc, char **argv)
{
    static struct pin pins[12 * 8];
    elf_firmware_t fw;
    avr_cycle_count_t limit;
    uint32_t flags = 0;
    int n = 0, state;
    char port;
    static const char *mpu_irq_names[2] = {"8>mpu.out", "32<mpu.in"};
    if (argc != 5 && argc != 6) {
        fprintf(stderr, "usage: trace MCU F_CPU PROGRAM.elf SECONDS [IMU_TRACE]\n");
        return 2;
    }
    avr_global_logger_set(to_stderr);
    memset(&fw, 0, sizeof fw);
    if (elf_read_firmware(argv[3], &fw) != 0) {
        fprintf(stderr, "trace: cannot read %s\n", argv[3]);
        return 2;
    }
    avr = avr_make_mcu_by_name(argv[1]);
    if (!avr) {
        fprintf(stderr, "trace: simavr has no core %s\n", argv[1]);
        return 2;
    }
    avr_init(avr);
    avr->frequency = (uint32_t)strtoul(argv[2], NULL, 10);
    avr->sleep = no_sleep;
    avr_load_firmware(avr, &fw);
    limit = (avr_cycle_count_t)(strtod(argv[4], NULL) * avr->frequency);

    for (port = 'A'; port <= 'L'; port++) {
        int bit;
        for (bit = 0; bit < 8; bit++) {
            avr_irq_t *irq = avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ(port), bit);
            if (irq) {
                pins[n].port = port;
                pins[n].bit = bit;
                avr_irq_register_notify(irq, on_pin, &pins[n]);
                n++;
            }
        }
    }
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), on_uart, NULL);
    avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
    flags &= ~(uint32_t)(AVR_UART_FLAG_STDIO | AVR_UART_FLAG_POLL_SLEEP);
    avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);

    if (argc == 6) {
        mpu.trace = fopen(argv[5], "r");
        if (!mpu.trace) {
            fprintf(stderr, "trace: cannot read %s\n", argv[5]);
            return 2;
        }
        mpu.irq = avr_alloc_irq(&avr->irq_pool, 0, 2, mpu_irq_names);
        avr_irq_register_notify(mpu.irq + TWI_IRQ_OUTPUT, on_twi, NULL);
        avr_connect_irq(mpu.irq + TWI_IRQ_INPUT, avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_INPUT));
        avr_connect_irq(avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT), mpu.irq + TWI_IRQ_OUTPUT);
    }

    do {
        state = avr_run(avr);
    } while (avr->cycle < limit && state != cpu_Done && state != cpu_Crashed);
    printf("end %llu %d\n", (unsigned long long)avr->cycle, state);
    return state == cpu_Crashed;
}
