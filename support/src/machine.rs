//! What the machine is: the one reader of the CPU's model and clock (`/proc/cpuinfo`) and of its
//! features (`is_x86_feature_detected!`), and [`describe`], the line every benchmark summary
//! and the tool's reports name beside their figures, so that a figure and its machine are
//! recorded together and alike.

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

/// The vector instruction sets a summary names: those deciding which leaf-test paths of kdrt
/// (`sse4.2`, `avx2`, `avx512`) and of Embree run.
const NAMED_FEATURES: [(&str, &str); 5] =
    [("sse4.2", "sse4.2"), ("avx", "avx"), ("avx2", "avx2"), ("fma", "fma"), ("avx512f", "avx512")];

/// One line describing this machine: CPU model, clock, logical cores, its vector instruction
/// sets and the system, for example `AMD EPYC 7B13 at 2450.000 MHz, 2 logical cores, sse4.2 avx
/// avx2 fma, linux 6.1.0`. Fields the system does not give are left out (the model falls back
/// to the architecture).
pub fn describe() -> String {
    let cpuinfo = CpuInfo::read();
    let model = cpuinfo.model().unwrap_or(std::env::consts::ARCH);
    let clock = cpuinfo.field("cpu MHz").map(|mhz| format!(" at {mhz} MHz")).unwrap_or_default();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let features: Vec<&str> = NAMED_FEATURES.iter().filter(|(f, _)| has_feature(f)).map(|&(_, name)| name).collect();
    let features = if features.is_empty() { "no vector extension named".to_string() } else { features.join(" ") };
    let kernel = std::fs::read_to_string("/proc/sys/kernel/osrelease").unwrap_or_default();
    let os = std::env::consts::OS;
    format!("{model}{clock}, {cores} logical cores, {features}, {os} {}", kernel.trim()).trim_end().to_string()
}

/// True when this CPU has the feature `name` (a name of `is_x86_feature_detected!`; panics on
/// a name it has no detection for). Always false off x86-64.
#[cfg(target_arch = "x86_64")]
pub fn has_feature(name: &str) -> bool {
    use std::arch::is_x86_feature_detected as has;
    match name {
        "sse3" => has!("sse3"),
        "ssse3" => has!("ssse3"),
        "sse4.1" => has!("sse4.1"),
        "sse4.2" => has!("sse4.2"),
        "popcnt" => has!("popcnt"),
        "avx" => has!("avx"),
        "f16c" => has!("f16c"),
        "rdrand" => has!("rdrand"),
        "avx2" => has!("avx2"),
        "fma" => has!("fma"),
        "bmi1" => has!("bmi1"),
        "bmi2" => has!("bmi2"),
        "lzcnt" => has!("lzcnt"),
        "avx512f" => has!("avx512f"),
        "avx512dq" => has!("avx512dq"),
        "avx512cd" => has!("avx512cd"),
        "avx512bw" => has!("avx512bw"),
        "avx512vl" => has!("avx512vl"),
        other => panic!("no detection for CPU feature {other}"),
    }
}

/// True when this CPU has the feature `name`: never, off x86-64.
#[cfg(not(target_arch = "x86_64"))]
pub fn has_feature(_: &str) -> bool {
    false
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

    #[test]
    fn the_description_names_the_cores_and_the_system() {
        let line = describe();
        assert!(line.contains("logical cores"), "{line}");
        assert!(line.contains(std::env::consts::OS), "{line}");
    }
}
