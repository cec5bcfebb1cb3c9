//! The `--html FILE` and `--mcap FILE` outputs of `da-tpp simulate` (`CONTRACTS.md` section 7): checked
//! before the run (exit 2 for a folder, a folder that does not exist or is read-only, or the world file
//! itself), written whole after it.

use std::path::{Path, PathBuf};

use tpp_geom::World;

use super::output::{check_outputs, write_atomic};
use super::CliError;
use crate::sim::SimOutcome;
use crate::views::{html::html_page, mcap::mcap_bytes, Replay};

/// The views asked for, with paths already checked.
#[derive(Clone, Debug, Default)]
pub struct ViewArgs {
    html: Option<PathBuf>,
    mcap: Option<PathBuf>,
}

impl ViewArgs {
    /// Checks the output paths against `world_file`.
    ///
    /// # Errors
    /// Bad input (exit 2), one sentence naming the path, when a path cannot take the view.
    pub fn checked(html: Option<&Path>, mcap: Option<&Path>, world_file: &Path) -> Result<Self, CliError> {
        let outputs: Vec<&Path> = [html, mcap].into_iter().flatten().collect();
        check_outputs(&[world_file], &outputs)?;
        Ok(Self {
            html: html.map(Path::to_path_buf),
            mcap: mcap.map(Path::to_path_buf),
        })
    }

    /// True when any view is asked for (the run must then record its scans, map changes and paths).
    pub fn wanted(&self) -> bool {
        self.html.is_some() || self.mcap.is_some()
    }

    /// Writes the views of a run.
    ///
    /// # Errors
    /// A failure (exit 1) when a file cannot be written.
    pub fn write(&self, world: &World, out: &SimOutcome) -> Result<(), CliError> {
        if self.html.is_none() && self.mcap.is_none() {
            return Ok(());
        }
        let replay = Replay::from_outcome(world, out);
        if let Some(path) = &self.html {
            write_view(path, html_page(&replay).as_bytes(), "HTML replay")?;
        }
        if let Some(path) = &self.mcap {
            let bytes =
                mcap_bytes(&replay).map_err(|e| CliError::failure(format!("cannot encode the MCAP file: {e}")))?;
            write_view(path, &bytes, "MCAP file")?;
        }
        Ok(())
    }
}

fn write_view(path: &Path, bytes: &[u8], what: &str) -> Result<(), CliError> {
    write_atomic(path, bytes).map_err(|e| CliError {
        message: format!("{what}: {}", e.message),
        ..e
    })
}
