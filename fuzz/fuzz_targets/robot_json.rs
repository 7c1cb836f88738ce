//! Robot files: any bytes give a valid robot or an error, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(robot) = twotail::Robot::from_json(text) {
            assert!(robot.validate().is_ok());
            // What validates must also build the SI swimmer.
            robot.swimmer().expect("a valid robot builds");
        }
    }
});
