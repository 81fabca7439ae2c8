//! The random streams a master seed is split into, one domain each, so that the
//! chart's confirmation, the search, the diagnoses and the suggestions never draw the
//! same numbers: a stream's seed is the master seed mixed with its domain
//! ([`Stream::seed`]). The domains are ASCII words as 64-bit constants; they are part
//! of every output's bytes, so they never change.

use super::rng::mix64;

/// One stream derived from a master seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stream {
    /// The tail estimator's pilot cases ("tailpilo").
    TailPilot,
    /// The tail estimator's importance-sampled cases ("tail-is!").
    TailImportance,
    /// The design search ("design-s"), unrelated to the confirmation's numbers.
    Search,
    /// The diagnosis of a row not passing ("why-fail").
    Why,
    /// The diagnosis's landings at the ends of the temperature range ("why-ends"),
    /// derived from [`Stream::Why`]'s seed.
    WhyEnds,
    /// The diagnosis's primary families ("why-fams"), derived from [`Stream::Why`]'s
    /// seed.
    WhyFamilies,
    /// The suggested chart's confirmation ("suggest-").
    Suggest,
    /// The suggestions' trials ("trial-se"), one sub-stream a trial.
    Trial,
}

impl Stream {
    /// Every stream.
    pub const ALL: [Stream; 8] = [
        Stream::TailPilot,
        Stream::TailImportance,
        Stream::Search,
        Stream::Why,
        Stream::WhyEnds,
        Stream::WhyFamilies,
        Stream::Suggest,
        Stream::Trial,
    ];

    /// The stream's domain: the ASCII of its name in one word.
    pub const fn domain(self) -> u64 {
        match self {
            Stream::TailPilot => 0x7461_696C_7069_6C6F,
            Stream::TailImportance => 0x7461_696C_2D69_7321,
            Stream::Search => 0x6465_7369_676E_2D73,
            Stream::Why => 0x7768_792D_6661_696C,
            Stream::WhyEnds => 0x7768_792D_656E_6473,
            Stream::WhyFamilies => 0x7768_792D_6661_6D73,
            Stream::Suggest => 0x7375_6767_6573_742D,
            Stream::Trial => 0x7472_6961_6C2D_7365,
        }
    }

    /// The stream's seed for master seed `seed`.
    pub fn seed(self, seed: u64) -> u64 {
        mix64(seed ^ self.domain())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_stream_has_a_domain_of_its_own_and_seeds_of_its_own() {
        for (i, a) in Stream::ALL.iter().enumerate() {
            for b in &Stream::ALL[i + 1..] {
                assert_ne!(a.domain(), b.domain(), "{a:?} and {b:?}");
                for seed in [0, 1, 11, u64::MAX] {
                    assert_ne!(a.seed(seed), b.seed(seed), "{a:?} and {b:?} at {seed}");
                }
            }
        }
    }

    #[test]
    fn the_domains_spell_their_names() {
        let word = |s: Stream| String::from_utf8(s.domain().to_be_bytes().to_vec()).unwrap();
        assert_eq!(word(Stream::Search), "design-s");
        assert_eq!(word(Stream::Why), "why-fail");
        assert_eq!(word(Stream::TailPilot), "tailpilo");
    }
}
