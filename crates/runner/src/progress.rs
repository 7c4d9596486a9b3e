//! A progress line on stderr (poses done, rate, ETA), only when stderr is a terminal.

use std::io::{IsTerminal, Write};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

pub(crate) struct Progress {
    done: Arc<AtomicUsize>,
    stop: Arc<AtomicBool>,
    handle: Option<JoinHandle<()>>,
}

impl Progress {
    pub(crate) fn start(total: usize, wanted: bool) -> Progress {
        let done = Arc::new(AtomicUsize::new(0));
        let stop = Arc::new(AtomicBool::new(false));
        let handle = (wanted && std::io::stderr().is_terminal()).then(|| {
            let (done, stop) = (done.clone(), stop.clone());
            std::thread::spawn(move || {
                let t0 = Instant::now();
                while !stop.load(Ordering::Relaxed) {
                    std::thread::sleep(Duration::from_millis(250));
                    let d = done.load(Ordering::Relaxed);
                    let secs = t0.elapsed().as_secs_f64();
                    let rate = d as f64 / secs.max(1e-9);
                    let eta = if rate > 0.0 {
                        (total - d.min(total)) as f64 / rate
                    } else {
                        f64::NAN
                    };
                    eprint!("\r{d}/{total} poses, {rate:.0} poses/s, ETA {eta:.0} s   ");
                    let _ = std::io::stderr().flush();
                }
                eprintln!();
            })
        });
        Progress { done, stop, handle }
    }

    pub(crate) fn tick(&self) {
        self.done.fetch_add(1, Ordering::Relaxed);
    }

    pub(crate) fn finish(mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}
