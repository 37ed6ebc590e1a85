//! A transport delay of whole control periods between sampling and the command reaching the
//! plant.

use nalgebra::SVector;

/// A FIFO of `d` commands: the command computed at sample `k` reaches the plant at sample
/// `k + d`; before the first one arrives the plant receives zero. Storage is reserved once.
#[derive(Debug, Clone, PartialEq)]
pub struct Delay<const N: usize> {
    queue: Vec<SVector<f64, N>>,
    next: usize,
}

impl<const N: usize> Delay<N> {
    /// A delay of `periods` control periods (0 = none).
    pub fn new(periods: usize) -> Self {
        Self {
            queue: vec![SVector::zeros(); periods],
            next: 0,
        }
    }

    /// The delay in periods.
    pub fn periods(&self) -> usize {
        self.queue.len()
    }

    /// Pushes the command of this sample; returns the one that reaches the plant now.
    pub fn push(&mut self, command: SVector<f64, N>) -> SVector<f64, N> {
        if self.queue.is_empty() {
            return command;
        }
        let out = std::mem::replace(&mut self.queue[self.next], command);
        self.next = (self.next + 1) % self.queue.len();
        out
    }
}
