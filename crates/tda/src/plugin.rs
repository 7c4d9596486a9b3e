//! The cablebench side of the external-method protocol (`plugins/PROTOCOL.md`, version
//! [`PROTOCOL_VERSION`]): a pool of plugin processes, each started once and kept for the
//! run, fed batches of poses through its stdin and read back through its stdout.
//!
//! Every frame is a 16-byte header (the magic `CBXP`, a `u32` kind, a `u64` payload length,
//! little-endian) and its payload. Floating-point data travels as raw little-endian `f64`, so
//! a plugin reads each array in place (NumPy's `frombuffer`, a C cast) and no number is
//! rounded through decimal text on the way.
//!
//! A plugin is never trusted to behave: a process that exits, hangs past the timeout, writes
//! a frame the protocol does not allow or answers for the wrong number of poses fails its
//! batch with a [`PluginFailure`], is killed, and the pool gives up on the plugin (every later
//! batch fails at once with the same message), so a hanging plugin costs one timeout, not one
//! per batch. The answers themselves are checked by the caller like any method's.

use std::collections::VecDeque;
use std::io::{Read, Write};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};
use thiserror::Error;

/// The protocol version this build speaks; the handshake fails on any other.
pub const PROTOCOL_VERSION: u32 = 1;
/// The first four bytes of every frame.
pub const MAGIC: [u8; 4] = *b"CBXP";
/// The largest payload accepted from a plugin (1 GiB): a length beyond it is garbage, not a
/// reason to allocate.
const MAX_PAYLOAD: u64 = 1 << 30;
/// How much of a plugin's stderr is kept for messages, bytes.
const STDERR_TAIL: usize = 2000;
/// How long a plugin may take to exit once its stdin is closed before it is killed.
const EXIT_GRACE: Duration = Duration::from_secs(2);

/// The kind of a frame (its second header field).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum FrameKind {
    /// cablebench → plugin: the protocol version, the cable count and a JSON description.
    Hello = 1,
    /// plugin → cablebench: the version it accepts and its own description.
    Ready = 2,
    /// cablebench → plugin: a batch of poses.
    Solve = 3,
    /// plugin → cablebench: the answers to one batch.
    Answer = 4,
    /// plugin → cablebench: a message explaining why it cannot go on.
    Error = 5,
}

/// Why a plugin failed a batch; every message names the command.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PluginFailure {
    /// The process could not be started.
    #[error("`{command}` could not be started: {reason}")]
    Spawn {
        /// The command line.
        command: String,
        /// The operating system's reason.
        reason: String,
    },
    /// The process closed its output (exited or crashed) before answering.
    #[error("`{command}` stopped before answering ({exit}){}", stderr_said(.stderr))]
    Exited {
        /// The command line.
        command: String,
        /// How the process ended.
        exit: String,
        /// The end of its stderr.
        stderr: String,
    },
    /// No answer within the per-batch timeout.
    #[error("`{command}` did not answer within {seconds} s (a batch of {poses} poses); it was killed{}", stderr_said(.stderr))]
    Timeout {
        /// The command line.
        command: String,
        /// Poses in the batch.
        poses: usize,
        /// The timeout.
        seconds: f64,
        /// The end of its stderr.
        stderr: String,
    },
    /// The process wrote what the protocol does not allow.
    #[error("`{command}` broke the protocol: {what}{}", stderr_said(.stderr))]
    Protocol {
        /// The command line.
        command: String,
        /// What was wrong.
        what: String,
        /// The end of its stderr.
        stderr: String,
    },
    /// The plugin sent an error frame.
    #[error("`{command}` reported an error: {message}")]
    Reported {
        /// The command line.
        command: String,
        /// Its message.
        message: String,
    },
    /// An earlier batch failed and the pool gave up on the plugin.
    #[error("not run: an earlier batch failed ({first})")]
    GaveUp {
        /// The first failure's message.
        first: String,
    },
}

fn stderr_said(stderr: &str) -> String {
    if stderr.trim().is_empty() {
        String::new()
    } else {
        format!("; its stderr ended with: {}", stderr.trim())
    }
}

/// A frame read from a plugin.
#[derive(Debug)]
struct Frame {
    kind: u32,
    payload: Vec<u8>,
}

/// The 16-byte header of a frame of `kind` with `len` payload bytes.
pub fn frame_header(kind: FrameKind, len: usize) -> [u8; 16] {
    let mut h = [0u8; 16];
    h[..4].copy_from_slice(&MAGIC);
    h[4..8].copy_from_slice(&(kind as u32).to_le_bytes());
    h[8..].copy_from_slice(&(len as u64).to_le_bytes());
    h
}

/// Reads one frame; `Ok(None)` at a clean end of stream before a header.
fn read_frame(input: &mut impl Read) -> Result<Option<Frame>, String> {
    let mut header = [0u8; 16];
    let mut got = 0;
    while got < header.len() {
        match input.read(&mut header[got..]) {
            Ok(0) if got == 0 => return Ok(None),
            Ok(0) => {
                return Err(format!(
                    "the stream ended inside a frame header ({got} of 16 bytes)"
                ))
            }
            Ok(k) => got += k,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(format!("reading its output failed: {e}")),
        }
    }
    if header[..4] != MAGIC {
        return Err(format!(
            "a frame did not start with the magic `CBXP` but with bytes {:02x?}",
            &header[..4]
        ));
    }
    let kind = u32::from_le_bytes(header[4..8].try_into().expect("4 bytes"));
    let len = u64::from_le_bytes(header[8..].try_into().expect("8 bytes"));
    if len > MAX_PAYLOAD {
        return Err(format!(
            "a frame announced {len} bytes, more than the 1 GiB allowed"
        ));
    }
    let mut payload = vec![0u8; len as usize];
    input
        .read_exact(&mut payload)
        .map_err(|e| format!("the stream ended inside a frame of {len} bytes ({e})"))?;
    Ok(Some(Frame { kind, payload }))
}

/// One running plugin: its process, a thread writing its stdin (so a plugin that stops
/// reading cannot block the caller past the timeout), one reading its stdout into a channel
/// and one keeping the tail of its stderr.
struct Process {
    child: Child,
    to_plugin: Option<Sender<Vec<u8>>>,
    from_plugin: Receiver<Result<Frame, String>>,
    threads: Vec<JoinHandle<()>>,
    stderr: Arc<Mutex<VecDeque<u8>>>,
}

impl Process {
    fn spawn(argv: &[String], command: &str) -> Result<Process, PluginFailure> {
        let mut child = Command::new(&argv[0])
            .args(&argv[1..])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| PluginFailure::Spawn {
                command: command.to_string(),
                reason: e.to_string(),
            })?;
        let stdin: ChildStdin = child.stdin.take().expect("piped");
        let stdout: ChildStdout = child.stdout.take().expect("piped");
        let mut stderr_pipe = child.stderr.take().expect("piped");
        let (to_plugin, writes) = mpsc::channel::<Vec<u8>>();
        let (frames, from_plugin) = mpsc::channel();
        let stderr = Arc::new(Mutex::new(VecDeque::new()));
        let tail = Arc::clone(&stderr);
        let threads = vec![
            std::thread::spawn(move || {
                let mut stdin = stdin;
                for buffer in writes {
                    if stdin
                        .write_all(&buffer)
                        .and_then(|()| stdin.flush())
                        .is_err()
                    {
                        break;
                    }
                }
                // Dropping stdin here closes it: the plugin's signal to exit.
            }),
            std::thread::spawn(move || {
                let mut stdout = std::io::BufReader::with_capacity(1 << 16, stdout);
                loop {
                    let frame = read_frame(&mut stdout);
                    let end = !matches!(frame, Ok(Some(_)));
                    let sent = match frame {
                        Ok(Some(f)) => frames.send(Ok(f)),
                        Ok(None) => frames.send(Err(String::new())),
                        Err(e) => frames.send(Err(e)),
                    };
                    if end || sent.is_err() {
                        break;
                    }
                }
            }),
            std::thread::spawn(move || {
                let mut chunk = [0u8; 4096];
                while let Ok(k) = stderr_pipe.read(&mut chunk) {
                    if k == 0 {
                        break;
                    }
                    let mut tail = tail.lock().unwrap_or_else(|e| e.into_inner());
                    tail.extend(&chunk[..k]);
                    while tail.len() > STDERR_TAIL {
                        tail.pop_front();
                    }
                }
            }),
        ];
        Ok(Process {
            child,
            to_plugin: Some(to_plugin),
            from_plugin,
            threads,
            stderr,
        })
    }

    fn stderr_tail(&self) -> String {
        let tail = self.stderr.lock().unwrap_or_else(|e| e.into_inner());
        String::from_utf8_lossy(&tail.iter().copied().collect::<Vec<u8>>()).into_owned()
    }

    /// Sends `buffer` and waits up to `timeout` for one frame back.
    fn exchange(
        &mut self,
        buffer: Vec<u8>,
        timeout: Duration,
        command: &str,
        poses: usize,
    ) -> Result<Frame, PluginFailure> {
        let sent = self.to_plugin.as_ref().map(|tx| tx.send(buffer));
        let reply = match sent {
            Some(Ok(())) => self.from_plugin.recv_timeout(timeout),
            _ => Err(RecvTimeoutError::Disconnected),
        };
        match reply {
            Ok(Ok(frame)) => Ok(frame),
            Ok(Err(what)) if !what.is_empty() => {
                self.stop();
                Err(PluginFailure::Protocol {
                    command: command.to_string(),
                    what,
                    stderr: self.stderr_tail(),
                })
            }
            Ok(Err(_)) | Err(RecvTimeoutError::Disconnected) => {
                let exit = self.stop();
                Err(PluginFailure::Exited {
                    command: command.to_string(),
                    exit,
                    stderr: self.stderr_tail(),
                })
            }
            Err(RecvTimeoutError::Timeout) => {
                let _ = self.child.kill();
                self.stop();
                Err(PluginFailure::Timeout {
                    command: command.to_string(),
                    poses,
                    seconds: timeout.as_secs_f64(),
                    stderr: self.stderr_tail(),
                })
            }
        }
    }

    /// Closes stdin, waits [`EXIT_GRACE`] for the process to exit (then kills it), joins the
    /// threads; returns how it ended.
    fn stop(&mut self) -> String {
        self.to_plugin = None;
        let deadline = Instant::now() + EXIT_GRACE;
        let status = loop {
            match self.child.try_wait() {
                Ok(Some(status)) => break Some(status),
                Ok(None) if Instant::now() < deadline => {
                    std::thread::sleep(Duration::from_millis(5))
                }
                _ => {
                    let _ = self.child.kill();
                    break self.child.wait().ok();
                }
            }
        };
        // The pipes close with the process; a grandchild holding them open (a wrapper
        // script's child) must not hang the run, so threads still busy after the grace are
        // left to end on their own.
        let deadline = Instant::now() + EXIT_GRACE;
        while self.threads.iter().any(|t| !t.is_finished()) && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(2));
        }
        for t in self.threads.drain(..) {
            if t.is_finished() {
                let _ = t.join();
            }
        }
        match status {
            Some(s) => s.to_string(),
            None => "its exit status is unknown".into(),
        }
    }
}

impl Drop for Process {
    fn drop(&mut self) {
        if !self.threads.is_empty() {
            self.stop();
        }
    }
}

/// A plugin's answers to one batch, decoded and checked against the protocol's lengths.
#[derive(Debug, Clone, PartialEq)]
pub struct Answers {
    /// Tensions, pose-major (`poses × cables`).
    pub tensions: Vec<f64>,
    /// The method's own time per pose, ns, as the plugin measured it.
    pub own_ns: Vec<u64>,
    /// Iterations per pose.
    pub iterations: Vec<u32>,
    /// Status codes per pose (see [`status_of_code`]).
    pub status: Vec<u8>,
}

/// The status a plugin's code stands for (`plugins/PROTOCOL.md`), `None` for an unknown code.
pub fn status_of_code(code: u8) -> Option<crate::Status> {
    use crate::Status;
    Some(match code {
        0 => Status::Solved,
        1 => Status::AlmostSolved,
        2 => Status::Infeasible,
        3 => Status::MaxIterations,
        4 => Status::NumericalError,
        5 => Status::RankDeficient,
        _ => return None,
    })
}

/// Decodes an answer payload for `poses` poses of `cables` cables.
fn decode_answers(payload: &[u8], poses: usize, cables: usize) -> Result<Answers, String> {
    if payload.len() < 8 {
        return Err(format!(
            "an answer of {} bytes has no counts",
            payload.len()
        ));
    }
    let m = u32::from_le_bytes(payload[..4].try_into().expect("4 bytes")) as usize;
    let n = u32::from_le_bytes(payload[4..8].try_into().expect("4 bytes")) as usize;
    if m != poses || n != cables {
        return Err(format!(
            "it answered for {m} poses of {n} cables; the batch had {poses} poses of {cables} cables"
        ));
    }
    let expected = 8 + m * n * 8 + m * 8 + m * 4 + m;
    if payload.len() != expected {
        return Err(format!(
            "an answer for {m} poses of {n} cables is {expected} bytes, this one {}",
            payload.len()
        ));
    }
    let (tensions, rest) = payload[8..].split_at(m * n * 8);
    let (own, rest) = rest.split_at(m * 8);
    let (iterations, status) = rest.split_at(m * 4);
    let answers = Answers {
        tensions: tensions
            .chunks_exact(8)
            .map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")))
            .collect(),
        own_ns: own
            .chunks_exact(8)
            .map(|b| u64::from_le_bytes(b.try_into().expect("8 bytes")))
            .collect(),
        iterations: iterations
            .chunks_exact(4)
            .map(|b| u32::from_le_bytes(b.try_into().expect("4 bytes")))
            .collect(),
        status: status.to_vec(),
    };
    if let Some(k) = answers
        .status
        .iter()
        .position(|&c| status_of_code(c).is_none())
    {
        return Err(format!(
            "pose {k} of the batch has status code {}, not one of 0-5",
            answers.status[k]
        ));
    }
    Ok(answers)
}

/// How to start a plugin and what to tell it.
#[derive(Debug, Clone)]
pub struct PluginCommand {
    /// The program and its arguments.
    pub argv: Vec<String>,
    /// The per-batch timeout.
    pub timeout: Duration,
    /// The handshake's description of the variant (JSON).
    pub hello: String,
    /// Cables per pose.
    pub cables: usize,
}

impl PluginCommand {
    /// The command line, for messages.
    pub fn display(&self) -> String {
        self.argv.join(" ")
    }
}

/// Started plugins of one method variant, one per thread that asked at the same time
/// (at most one per worker of the run), reused batch after batch.
#[derive(Debug)]
pub struct PluginPool {
    command: PluginCommand,
    idle: Mutex<Vec<ProcessSlot>>,
    failure: Mutex<Option<PluginFailure>>,
}

/// A process kept between batches (a newtype so the pool can derive `Debug`).
struct ProcessSlot(Process);

impl std::fmt::Debug for ProcessSlot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "plugin process {}", self.0.child.id())
    }
}

impl PluginPool {
    /// A pool that starts `command` on first use.
    pub fn new(command: PluginCommand) -> PluginPool {
        PluginPool {
            command,
            idle: Mutex::new(Vec::new()),
            failure: Mutex::new(None),
        }
    }

    /// The command this pool starts.
    pub fn command(&self) -> &PluginCommand {
        &self.command
    }

    /// The first failure, if the pool gave up on its plugin.
    pub fn failure(&self) -> Option<PluginFailure> {
        self.failure
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }

    /// Sends one encoded `Solve` frame of `poses` poses and returns the decoded answers.
    pub fn solve(&self, frame: Vec<u8>, poses: usize) -> Result<Answers, PluginFailure> {
        if let Some(first) = self.failure() {
            return Err(PluginFailure::GaveUp {
                first: first.to_string(),
            });
        }
        let taken = self.idle.lock().unwrap_or_else(|e| e.into_inner()).pop();
        let result = match taken {
            Some(ProcessSlot(p)) => Ok(p),
            None => self.start(),
        }
        .and_then(|mut p| self.exchange_answers(&mut p, frame, poses).map(|a| (p, a)));
        match result {
            Ok((p, answers)) => {
                self.idle
                    .lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .push(ProcessSlot(p));
                Ok(answers)
            }
            Err(failure) => {
                let mut first = self.failure.lock().unwrap_or_else(|e| e.into_inner());
                first.get_or_insert_with(|| failure.clone());
                drop(first);
                // The others are stopped too: the pool gives up on the plugin.
                self.idle.lock().unwrap_or_else(|e| e.into_inner()).clear();
                Err(failure)
            }
        }
    }

    fn exchange_answers(
        &self,
        p: &mut Process,
        frame: Vec<u8>,
        poses: usize,
    ) -> Result<Answers, PluginFailure> {
        let cmd = self.command.display();
        let reply = p.exchange(frame, self.command.timeout, &cmd, poses)?;
        match reply.kind {
            k if k == FrameKind::Answer as u32 => {
                decode_answers(&reply.payload, poses, self.command.cables).map_err(|what| {
                    p.stop();
                    PluginFailure::Protocol {
                        command: cmd,
                        what,
                        stderr: p.stderr_tail(),
                    }
                })
            }
            k => Err(self.unexpected(p, k, &reply.payload, "an answer")),
        }
    }

    /// Starts a process and completes the handshake.
    fn start(&self) -> Result<Process, PluginFailure> {
        let cmd = self.command.display();
        let mut p = Process::spawn(&self.command.argv, &cmd)?;
        let hello = self.command.hello.as_bytes();
        let mut frame = Vec::with_capacity(16 + 8 + hello.len());
        frame.extend_from_slice(&frame_header(FrameKind::Hello, 8 + hello.len()));
        frame.extend_from_slice(&PROTOCOL_VERSION.to_le_bytes());
        frame.extend_from_slice(&(self.command.cables as u32).to_le_bytes());
        frame.extend_from_slice(hello);
        let reply = p.exchange(frame, self.command.timeout, &cmd, 0)?;
        if reply.kind != FrameKind::Ready as u32 {
            return Err(self.unexpected(&mut p, reply.kind, &reply.payload, "`ready`"));
        }
        let version = reply
            .payload
            .get(..4)
            .map(|b| u32::from_le_bytes(b.try_into().expect("4 bytes")));
        if version != Some(PROTOCOL_VERSION) {
            p.stop();
            return Err(PluginFailure::Protocol {
                command: cmd,
                what: format!(
                    "it accepted protocol version {}, this build speaks version {PROTOCOL_VERSION}",
                    version.map_or("(none)".into(), |v| v.to_string())
                ),
                stderr: p.stderr_tail(),
            });
        }
        Ok(p)
    }

    /// The failure for a frame of kind `kind` where `wanted` was expected.
    fn unexpected(
        &self,
        p: &mut Process,
        kind: u32,
        payload: &[u8],
        wanted: &str,
    ) -> PluginFailure {
        p.stop();
        let command = self.command.display();
        if kind == FrameKind::Error as u32 {
            return PluginFailure::Reported {
                command,
                message: String::from_utf8_lossy(payload).trim().to_string(),
            };
        }
        PluginFailure::Protocol {
            command,
            what: format!("it sent a frame of kind {kind} where {wanted} was due"),
            stderr: p.stderr_tail(),
        }
    }
}

/// Splits a command line into words: whitespace separates, single or double quotes keep
/// spaces within a word, and nothing else is interpreted (no shell runs it).
pub fn split_command(line: &str) -> Result<Vec<String>, String> {
    let mut words = Vec::new();
    let mut word = String::new();
    let mut in_word = false;
    let mut quote: Option<char> = None;
    for c in line.chars() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), c) => word.push(c),
            (None, '\'' | '"') => {
                quote = Some(c);
                in_word = true;
            }
            (None, c) if c.is_whitespace() => {
                if in_word {
                    words.push(std::mem::take(&mut word));
                    in_word = false;
                }
            }
            (None, c) => {
                word.push(c);
                in_word = true;
            }
        }
    }
    if let Some(q) = quote {
        return Err(format!("the quote {q} is not closed"));
    }
    if in_word {
        words.push(word);
    }
    if words.is_empty() {
        return Err("the command is empty".into());
    }
    Ok(words)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_split_on_spaces_and_keep_quoted_ones() {
        assert_eq!(
            split_command("python3  'my dir/m.py' --p \"4\"").unwrap(),
            ["python3", "my dir/m.py", "--p", "4"]
        );
        assert!(split_command("python3 'open").is_err());
        assert!(split_command("   ").is_err());
        assert_eq!(split_command("''").unwrap(), [""]);
    }

    #[test]
    fn answers_are_decoded_only_at_the_exact_length() {
        let (m, n) = (2usize, 3usize);
        let mut payload = Vec::new();
        payload.extend_from_slice(&(m as u32).to_le_bytes());
        payload.extend_from_slice(&(n as u32).to_le_bytes());
        for k in 0..m * n {
            payload.extend_from_slice(&(k as f64 + 0.5).to_le_bytes());
        }
        payload.extend_from_slice(&7u64.to_le_bytes());
        payload.extend_from_slice(&9u64.to_le_bytes());
        payload.extend_from_slice(&1u32.to_le_bytes());
        payload.extend_from_slice(&2u32.to_le_bytes());
        payload.extend_from_slice(&[0, 2]);
        let a = decode_answers(&payload, m, n).unwrap();
        assert_eq!(a.tensions, [0.5, 1.5, 2.5, 3.5, 4.5, 5.5]);
        assert_eq!(a.own_ns, [7, 9]);
        assert_eq!(a.iterations, [1, 2]);
        assert_eq!(a.status, [0, 2]);
        assert!(decode_answers(&payload, 3, n)
            .unwrap_err()
            .contains("3 poses"));
        assert!(decode_answers(&payload[..payload.len() - 1], m, n)
            .unwrap_err()
            .contains("bytes"));
        let mut bad = payload.clone();
        *bad.last_mut().unwrap() = 9;
        assert!(decode_answers(&bad, m, n)
            .unwrap_err()
            .contains("status code 9"));
    }

    #[test]
    fn frames_are_read_back_and_garbage_is_named() {
        let mut bytes = frame_header(FrameKind::Ready, 3).to_vec();
        bytes.extend_from_slice(b"abc");
        let f = read_frame(&mut bytes.as_slice()).unwrap().unwrap();
        assert_eq!((f.kind, f.payload.as_slice()), (2, &b"abc"[..]));
        assert!(read_frame(&mut &b""[..]).unwrap().is_none());
        assert!(read_frame(&mut &b"hello world, not a frame"[..])
            .unwrap_err()
            .contains("magic"));
        let mut huge = frame_header(FrameKind::Answer, 0).to_vec();
        huge[8..].copy_from_slice(&u64::MAX.to_le_bytes());
        assert!(read_frame(&mut huge.as_slice())
            .unwrap_err()
            .contains("1 GiB"));
        assert!(read_frame(&mut &bytes[..10])
            .unwrap_err()
            .contains("header"));
    }
}
