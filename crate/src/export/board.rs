//! Flash fit per board: whether a `gait.h` table fits the flash of the boards it is played
//! back on. The CLI's summary and the page print it next to the table's byte count; a table that
//! does not fit is reported, not refused (the plan's `export.flash_budget_bytes` is the refusal).
//!
//! | board | flash \[bytes\] | kept back \[bytes\] | a 16-bit entry takes |
//! |---|---|---|---|
//! | Arduino Uno (ATmega328P) | 32 768 | 512 bootloader + [`PLAYBACK_PROGRAM_BYTES`] | 2 bytes |
//! | Arduino Mega 2560 (ATmega2560) | 262 144 | 8 192 bootloader + [`PLAYBACK_PROGRAM_BYTES`] | 2 bytes |
//! | dsPIC30F6014 | 147 456 | nothing (the program is yours) | one 24-bit word: 3 bytes |
//!
//! Sources: the ATmega328P and ATmega2560 data sheets (Microchip DS40002061, DS40002211: 32 KB
//! and 256 KB of flash); the Arduino AVR core's `boards.txt` (`uno.upload.maximum_size=32256`,
//! `mega.menu.cpu.atmega2560.upload.maximum_size=253952`: flash less the bootloader); the
//! dsPIC30F6011/6012/6013/6014 data sheet (DS70117: 144 KB of program flash, 48 K instruction
//! words of 24 bits; data read through PSV or table reads takes the lower 16 bits of a word, so
//! a table of N bytes takes 3N/2 bytes of flash). [`PLAYBACK_PROGRAM_BYTES`] is the playback
//! program of `examples/firmware/` (tests/mcu.rs builds both and checks it holds).

use super::firmware::table_bytes;
use crate::kinematics::Joints;
use crate::plan::BoardKind;
use serde::Serialize;
use std::fmt;

/// Flash kept for the playback program on the Arduino boards \[bytes\]: the larger of
/// `examples/firmware/avr` and the Arduino sketch `examples/firmware/arduino` (with `Servo.h`
/// and `Serial`), rounded up (tests/mcu.rs measures both with `avr-size`).
pub const PLAYBACK_PROGRAM_BYTES: u64 = 4_096;

/// A board the table may be played back on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Board {
    /// e.g. `Arduino Uno (ATmega328P)`.
    pub name: &'static str,
    /// Program flash \[bytes\].
    pub flash_bytes: u64,
    /// Flash the table cannot have: bootloader and playback program \[bytes\].
    pub kept_bytes: u64,
    /// Flash one 16-bit table entry takes \[bytes\].
    pub entry_flash_bytes: u64,
}

/// The boards of the fit report, smallest first.
pub const BOARDS: [Board; 3] = [
    Board {
        name: "Arduino Uno (ATmega328P)",
        flash_bytes: 32_768,
        kept_bytes: 512 + PLAYBACK_PROGRAM_BYTES,
        entry_flash_bytes: 2,
    },
    Board {
        name: "dsPIC30F6014",
        flash_bytes: 147_456,
        kept_bytes: 0,
        entry_flash_bytes: 3,
    },
    Board {
        name: "Arduino Mega 2560 (ATmega2560)",
        flash_bytes: 262_144,
        kept_bytes: 8_192 + PLAYBACK_PROGRAM_BYTES,
        entry_flash_bytes: 2,
    },
];

/// How a table fits one board.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Fit {
    pub board: &'static str,
    /// Flash the table takes on this board \[bytes\].
    pub table_flash_bytes: u64,
    /// Flash there is for it \[bytes\].
    pub free_bytes: u64,
    pub fits: bool,
}

/// `fits the Arduino Uno (ATmega328P): the table takes 15020 of the 28160 bytes free`, as the
/// CLI's summary and the page say it.
impl fmt::Display for Fit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let verdict = if self.fits { "fits" } else { "does NOT fit" };
        write!(
            f,
            "{verdict} the {}: the table takes {} of the {} bytes free",
            self.board, self.table_flash_bytes, self.free_bytes
        )
    }
}

/// The flash fit of the plan's board in one line, as the page shows it: `fit` (none for
/// generic C, whose board the user's flash decides) of a table of `table_bytes`.
pub fn flash_line(fit: Option<&Fit>, table_bytes: u64) -> String {
    match fit {
        Some(fit) => format!("Flash: {fit}"),
        None => format!(
            "Flash: the table takes {table_bytes} bytes; with generic C your board's flash decides"
        ),
    }
}

impl Board {
    /// How a table of `entries` 16-bit entries fits.
    pub fn fit(&self, entries: u64) -> Fit {
        let table_flash_bytes = entries * self.entry_flash_bytes;
        let free_bytes = self.flash_bytes - self.kept_bytes;
        Fit {
            board: self.name,
            table_flash_bytes,
            free_bytes,
            fits: table_flash_bytes <= free_bytes,
        }
    }

    /// How [`Fit`]'s numbers are counted on this board, for a person.
    pub fn kept_text(&self) -> String {
        if self.kept_bytes == 0 {
            format!(
                "a 16-bit entry takes a {}-bit word; your program not counted",
                8 * self.entry_flash_bytes
            )
        } else {
            format!(
                "{} less {} for the bootloader and the playback program",
                self.flash_bytes, self.kept_bytes
            )
        }
    }
}

/// The board of the plan's `export.board` in [`BOARDS`]; `None` for generic C, whose flash is
/// the user's to know.
pub fn of(kind: BoardKind) -> Option<&'static Board> {
    index(kind).map(|i| &BOARDS[i])
}

/// The index in [`BOARDS`] (and in [`fits`]) of the plan's `export.board`; `None` for generic C.
pub fn index(kind: BoardKind) -> Option<usize> {
    match kind {
        BoardKind::ArduinoUno => Some(0),
        BoardKind::Dspic30f6014 => Some(1),
        BoardKind::ArduinoMega => Some(2),
        BoardKind::GenericC => None,
    }
}

/// The board in words: its [`Board::name`], or for generic C what it stands for.
pub fn title(kind: BoardKind) -> &'static str {
    of(kind).map_or("generic C (any C99 compiler, plain const tables)", |b| {
        b.name
    })
}

/// How the table of `rows` rows of `joints` fits each of [`BOARDS`], one line per board with how
/// its flash is counted: the CLI summary's "flash fit" and the page's.
pub fn fit_lines(rows: usize, joints: Joints) -> Vec<String> {
    BOARDS
        .iter()
        .zip(fits(rows, joints))
        .map(|(b, fit)| format!("{fit} ({})", b.kept_text()))
        .collect()
}

/// How the table of `rows` rows of `joints` fits each of [`BOARDS`].
pub fn fits(rows: usize, joints: Joints) -> [Fit; BOARDS.len()] {
    let entries = table_bytes(rows, joints) / 2;
    BOARDS.map(|b| b.fit(entries))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_walk_fits_every_board_and_a_77_kb_walk_only_the_mega() {
        // 751 rows: 15 020 bytes; 3 851 rows: 77 020 bytes.
        let ten = Joints { hip_yaw: false };
        assert!(fits(751, ten).iter().all(|f| f.fits));
        let big = fits(3_851, ten);
        assert_eq!(
            big.map(|f| (f.board, f.table_flash_bytes, f.fits)),
            [
                ("Arduino Uno (ATmega328P)", 77_020, false),
                ("dsPIC30F6014", 115_530, true),
                ("Arduino Mega 2560 (ATmega2560)", 77_020, true),
            ]
        );
        assert_eq!(big[0].free_bytes, 32_768 - 512 - PLAYBACK_PROGRAM_BYTES);
    }

    #[test]
    fn each_board_kind_but_generic_c_is_one_of_the_boards() {
        assert_eq!(of(BoardKind::ArduinoUno).unwrap().flash_bytes, 32_768);
        assert_eq!(of(BoardKind::ArduinoMega).unwrap().flash_bytes, 262_144);
        assert_eq!(of(BoardKind::Dspic30f6014).unwrap().entry_flash_bytes, 3);
        assert_eq!(of(BoardKind::GenericC), None);
        assert_eq!(
            title(BoardKind::ArduinoMega),
            "Arduino Mega 2560 (ATmega2560)"
        );
    }

    #[test]
    fn a_table_of_exactly_the_free_flash_fits_and_one_row_more_does_not() {
        let uno = BOARDS[0];
        let free = uno.flash_bytes - uno.kept_bytes;
        assert!(uno.fit(free / 2).fits);
        assert!(!uno.fit(free / 2 + 1).fits);
    }
}
