# Builds zmpwalk_arm.c for a Cortex-M3 (LM3S6965) with Debian's gcc-arm-none-eabi and runs it
# under qemu-system-arm with semihosting (the rows come out on the terminal).
#
#   make                  build/zmpwalk_arm.elf from ./gait.h
#   make GAIT=DIR run     gait.h from DIR; run it in qemu
#   make STABILIZER=1 IMU=FILE run
#                         the rows through stabilizer.h (beside gait.h), the IMU read from FILE
GAIT ?= .
BUILD ?= build
STABILIZER ?= 0
IMU ?= imu.txt
CC = arm-none-eabi-gcc
CFLAGS = -std=c99 -Os -Wall -Wextra -Werror -mcpu=cortex-m3 -mthumb -I$(GAIT)
DEPS = zmpwalk_arm.c lm3s6965.ld $(GAIT)/gait.h
ifneq ($(STABILIZER),0)
CFLAGS += -DZMPWALK_STABILIZER -DZMPWALK_IMU_TRACE='"$(IMU)"'
DEPS += $(GAIT)/stabilizer.h
endif
LDFLAGS = -nostartfiles -T lm3s6965.ld --specs=nano.specs --specs=rdimon.specs -Wl,--gc-sections

all: $(BUILD)/zmpwalk_arm.elf

$(BUILD)/zmpwalk_arm.elf: $(DEPS)
	@mkdir -p $(BUILD)
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ zmpwalk_arm.c

run: $(BUILD)/zmpwalk_arm.elf
	qemu-system-arm -M lm3s6965evb -nographic -monitor none -serial none \
		-semihosting-config enable=on,target=native -kernel $<

.PHONY: all run
