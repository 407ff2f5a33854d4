//! Nothing here: the derive's UI tests are in `tests/ui.rs`, with their cases in `tests/ui/`
//! (bad input, each with the compiler's message) and `tests/ui-pass/`.
