//! Writing a log: a schema and a channel per topic, a CDR message per channel per record.
use std::collections::BTreeMap;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use mcap::records::MessageHeader;
use tempfile::NamedTempFile;

use super::{CHANNEL_TYPES, CHANNELS, Record, cdr};
use crate::Error;

/// An MCAP log being written.
pub struct McapLog {
    path: PathBuf,
    tmp: NamedTempFile,
    writer: mcap::Writer<BufWriter<std::fs::File>>,
    channels: Vec<u16>,
    sequence: u32,
    buf: Vec<u8>,
    /// Messages written.
    pub messages: u64,
}

impl McapLog {
    /// Start a log that will appear at `path` when [`Self::finish`] succeeds.
    pub fn create(path: &Path) -> Result<Self, Error> {
        let err = |e: &dyn std::fmt::Display| log_error(path, e);
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        std::fs::create_dir_all(dir).map_err(|e| err(&e))?;
        let tmp = tempfile::Builder::new()
            .prefix(".lmc-sim.")
            .suffix(".mcap.tmp")
            .tempfile_in(dir)
            .map_err(|e| err(&e))?;
        let file = tmp.reopen().map_err(|e| err(&e))?;
        let mut writer = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .profile("ros2")
            .create(BufWriter::new(file))
            .map_err(|e| err(&e))?;
        let mut channels = Vec::new();
        for ((topic, fields), type_name) in CHANNELS.iter().zip(CHANNEL_TYPES) {
            let schema = cdr::schema(fields);
            let sid = writer
                .add_schema(
                    &cdr::schema_name(type_name),
                    cdr::SCHEMA_ENCODING,
                    schema.as_bytes(),
                )
                .map_err(|e| err(&e))?;
            let ch = writer.add_channel(sid, topic, cdr::MESSAGE_ENCODING, &BTreeMap::new());
            channels.push(ch.map_err(|e| err(&e))?);
        }
        Ok(McapLog {
            path: path.into(),
            tmp,
            writer,
            channels,
            sequence: 0,
            buf: Vec::with_capacity(64),
            messages: 0,
        })
    }

    /// Write one record at simulated time `t_ns` (a message per channel).
    pub fn write(&mut self, t_ns: u64, record: &Record) -> Result<(), Error> {
        for (ch, values) in self.channels.iter().zip(record.messages()) {
            cdr::encode(values.into_iter(), &mut self.buf)
                .map_err(|e| log_error(&self.path, &e))?;
            let header = MessageHeader {
                channel_id: *ch,
                sequence: self.sequence,
                log_time: t_ns,
                publish_time: t_ns,
            };
            self.writer
                .write_to_known_channel(&header, &self.buf)
                .map_err(|e| log_error(&self.path, &e))?;
            self.messages += 1;
        }
        self.sequence = self.sequence.wrapping_add(1);
        Ok(())
    }

    /// Finish the file and move it into place (mode 0644 like every lmc output).
    pub fn finish(mut self) -> Result<(), Error> {
        let path = self.path.clone();
        let err = |e: &dyn std::fmt::Display| log_error(&path, e);
        self.writer.finish().map_err(|e| err(&e))?;
        drop(self.writer);
        lmc_io::atomic::set_ordinary_mode(self.tmp.as_file()).map_err(|e| err(&e))?;
        self.tmp.as_file().sync_all().map_err(|e| err(&e))?;
        self.tmp.persist(&path).map_err(|e| err(&e.error))?;
        Ok(())
    }
}

/// The log error for `path`.
fn log_error(path: &Path, e: &dyn std::fmt::Display) -> Error {
    Error::Log {
        path: path.into(),
        message: e.to_string(),
    }
}
