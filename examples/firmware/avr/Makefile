# Builds zmpwalk_play.c with avr-gcc for an Arduino Uno (ATmega328P, the default) or Mega 2560.
# The playback itself, gait_player.h, is shared with the Arduino sketch and lives in its folder.
#
#   make                              build-atmega328p/zmpwalk_play.hex from ./gait.h
#   make MCU=atmega2560               the same for the Mega
#   make GAIT=../../../out DUMP=1     gait.h from another folder; rows dumped on the UART
#   make STABILIZER=1                 with IMU feedback: an MPU-6050 on I2C, stabilizer.h beside gait.h
#   make flash PORT=/dev/ttyACM0      upload with avrdude over the board's bootloader
#   make size                         flash and RAM use (avr-size)
MCU ?= atmega328p
F_CPU ?= 16000000
GAIT ?= .
BUILD ?= build-$(MCU)
PORT ?= /dev/ttyACM0
DUMP ?= 0
STABILIZER ?= 0
PLAYER = ../arduino/zmpwalk_servo

CC = avr-gcc
CFLAGS = -std=gnu99 -Os -Wall -Wextra -Werror -mmcu=$(MCU) -DF_CPU=$(F_CPU)UL -I$(GAIT) -I$(PLAYER)
ifneq ($(DUMP),0)
CFLAGS += -DZMPWALK_DUMP
endif
DEPS = zmpwalk_play.c $(PLAYER)/gait_player.h $(GAIT)/gait.h
ifneq ($(STABILIZER),0)
CFLAGS += -DZMPWALK_STABILIZER
DEPS += $(GAIT)/stabilizer.h
endif
# avrdude: the Uno's bootloader (optiboot) speaks arduino at 115200 baud, the Mega's stk500v2.
ifeq ($(MCU),atmega2560)
AVRDUDE = avrdude -p m2560 -c wiring -b 115200 -D
else
AVRDUDE = avrdude -p m328p -c arduino -b 115200
endif

all: $(BUILD)/zmpwalk_play.hex

$(BUILD)/zmpwalk_play.elf: $(DEPS)
	@mkdir -p $(BUILD)
	$(CC) $(CFLAGS) -o $@ zmpwalk_play.c

$(BUILD)/zmpwalk_play.hex: $(BUILD)/zmpwalk_play.elf
	avr-objcopy -O ihex -R .eeprom $< $@

size: $(BUILD)/zmpwalk_play.elf
	avr-size --format=avr --mcu=$(MCU) $<

flash: $(BUILD)/zmpwalk_play.hex
	$(AVRDUDE) -P $(PORT) -U flash:w:$<:i

clean:
	rm -rf $(BUILD)

.PHONY: all size flash clean
