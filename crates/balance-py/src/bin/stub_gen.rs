//! Writes `python/humanoid_balance/_native.pyi`, the stub of the compiled
//! module, from the bindings' types and doc comments; `--check` only
//! compares (exit status 1 if the committed stub is not current).

fn main() -> std::process::ExitCode {
    _native::stub::main()
}
