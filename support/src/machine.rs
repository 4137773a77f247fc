//! What the machine is, as `/proc/cpuinfo` says: the CPU model and clock that the tool's reports
//! and the benchmarks' summaries name beside their figures.

/// The text of `/proc/cpuinfo` (Linux); empty where it cannot be read, so that every field is
/// then absent.
#[derive(Clone, Debug, Default)]
pub struct CpuInfo {
    text: String,
}

impl CpuInfo {
    /// Reads `/proc/cpuinfo` now (the clock it reports changes with frequency scaling).
    pub fn read() -> CpuInfo {
        CpuInfo::parse(std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default())
    }

    /// The fields of `text`, in `/proc/cpuinfo`'s format (`name<tabs>: value` a line).
    pub fn parse(text: impl Into<String>) -> CpuInfo {
        CpuInfo { text: text.into() }
    }

    /// The value of the first line whose name starts with `name` (the first CPU's), trimmed.
    pub fn field(&self, name: &str) -> Option<&str> {
        let line = self.text.lines().find(|l| l.starts_with(name))?;
        line.split_once(':').map(|(_, value)| value.trim())
    }

    /// The CPU model (`model name`); absent on some architectures.
    pub fn model(&self) -> Option<&str> {
        self.field("model name")
    }

    /// The first CPU's clock in MHz (`cpu MHz`) as reported, zero included; absent on some
    /// architectures.
    pub fn mhz(&self) -> Option<f64> {
        self.field("cpu MHz")?.parse().ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_read_from_the_first_matching_line() {
        let info = CpuInfo::parse("processor\t: 0\nmodel name\t: Xeon\ncpu MHz\t\t: 2600.000\ncpu MHz\t\t: 1200.0\n");
        assert_eq!(info.model(), Some("Xeon"));
        assert_eq!(info.field("cpu MHz"), Some("2600.000"));
        assert_eq!(info.mhz(), Some(2600.0));
        let arm = CpuInfo::parse("model name : arm\n");
        assert_eq!(arm.mhz(), None);
        assert_eq!(CpuInfo::default().model(), None);
    }
}
