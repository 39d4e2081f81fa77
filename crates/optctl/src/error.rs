//! Command-line error: what went wrong and which exit code it maps to.

use std::fmt;

/// Why a command failed; decides the exit code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Failure {
    /// The user's input is wrong (file, element, value): exit code 2.
    BadInput,
    /// The input was valid but the run failed (divergence, solver failure): exit code 1.
    RunFailed,
    /// Stopped by Ctrl-C (SIGINT) after writing what was done: exit code 130, the shell's
    /// 128 + SIGINT.
    Interrupted,
}

/// An error the CLI prints (without a backtrace) before exiting non-zero.
#[derive(Debug)]
pub struct CliError {
    pub failure: Failure,
    pub message: String,
}

impl CliError {
    /// Bad input (exit code 2).
    pub fn input(message: impl Into<String>) -> Self {
        Self {
            failure: Failure::BadInput,
            message: message.into(),
        }
    }
    /// A failed run (exit code 1).
    pub fn run(message: impl Into<String>) -> Self {
        Self {
            failure: Failure::RunFailed,
            message: message.into(),
        }
    }
    /// Stopped by Ctrl-C (exit code 130).
    pub fn interrupted(message: impl Into<String>) -> Self {
        Self {
            failure: Failure::Interrupted,
            message: message.into(),
        }
    }
    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self.failure {
            Failure::BadInput => 2,
            Failure::RunFailed => 1,
            Failure::Interrupted => 130,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for CliError {}
