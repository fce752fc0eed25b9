//! The `tetcloud` binary: a thin shell over `tetcloud-cli`.

fn main() -> std::process::ExitCode {
    tetcloud_cli::main()
}
