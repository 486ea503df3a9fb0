//! [`SimError`], the one error type of the simulators.

use std::path::PathBuf;

/// Errors of the simulators. Each variant that wraps another error keeps it
/// as its [`std::error::Error::source`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// An error of `balance-core` (stabilizer or controller settings,
    /// polygons, a per-tick computation).
    #[error("balance-core")]
    Core(#[from] balance_core::Error),
    /// The robot model could not be built (`balance_core::model`).
    #[error("robot model")]
    Model(#[from] balance_core::model::ModelError),
    /// A URDF could not be parsed.
    #[error("URDF")]
    Urdf(#[from] urdf_rs::UrdfError),
    /// A name that the model, the settings or a list does not have.
    #[error("unknown {what} {name:?}{}", if expected.is_empty() { String::new() } else { format!("; expected one of {}", expected.join(", ")) })]
    UnknownName {
        /// What was looked up (e.g. `"frame"`, `"multibody scenario"`).
        what: &'static str,
        /// The name given.
        name: String,
        /// The names that exist, when the list is short.
        expected: Vec<String>,
    },
    /// An invalid simulator setting or input (a length, a non-finite or
    /// out-of-range value).
    #[error("invalid setting: {0}")]
    Setting(String),
    /// The rapier world lacks a body, link or joint that the simulator
    /// created (a bug of the simulator, not of its caller).
    #[error("rapier world: {0}")]
    Rapier(&'static str),
    /// Reading or writing a file failed.
    #[error("{}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// Writing a CSV file failed.
    #[error("{}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// The CSV error.
        #[source]
        source: csv::Error,
    },
    /// Drawing a figure failed.
    #[error("plot")]
    Plot(#[from] plotters::drawing::DrawingAreaErrorKind<std::io::Error>),
}

impl SimError {
    /// An [`SimError::Io`] for `path`.
    pub fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.into();
        move |source| Self::Io { path, source }
    }

    /// An [`SimError::UnknownName`] without a list of the known names.
    pub(crate) fn unknown(what: &'static str, name: &str) -> Self {
        Self::UnknownName {
            what,
            name: name.to_owned(),
            expected: Vec::new(),
        }
    }

    /// The message with every source's, `outer: inner: ...` (what a
    /// command line prints).
    pub fn chain(&self) -> String {
        let mut s = self.to_string();
        let mut e: Option<&dyn std::error::Error> = std::error::Error::source(self);
        while let Some(inner) = e {
            s.push_str(": ");
            s.push_str(&inner.to_string());
            e = inner.source();
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::error::Error as _;

    #[test]
    fn sources_are_kept_and_chained() {
        let e =
            SimError::io("/no/such/dir/x.csv")(std::io::Error::from(std::io::ErrorKind::NotFound));
        assert!(e.source().is_some());
        assert!(
            e.chain().starts_with("/no/such/dir/x.csv: "),
            "{}",
            e.chain()
        );
        let e = SimError::from(balance_core::Error::NonFinite { name: "x" });
        assert!(e.source().is_some());
        assert_eq!(
            e.chain(),
            format!(
                "balance-core: {}",
                balance_core::Error::NonFinite { name: "x" }
            )
        );
        let e = SimError::UnknownName {
            what: "controller",
            name: "pid".into(),
            expected: vec!["off".into(), "hold".into()],
        };
        assert_eq!(
            e.to_string(),
            "unknown controller \"pid\"; expected one of off, hold"
        );
    }
}
