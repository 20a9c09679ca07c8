//! Fuzz target `ros2_bag`: see [`fuzz_harness::ros2_bag`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = fuzz_harness::ros2_bag(data);
});
