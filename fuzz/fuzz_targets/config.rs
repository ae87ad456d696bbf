//! Every config codec of user input: the TOML run configs of each learner (`config.txt`,
//! `--config`) with their checks, and the envs' `key=value` pairs.
#![no_main]

use libfuzzer_sys::fuzz_target;
use praxis_report::config_codec::from_text;

fuzz_target!(|data: &[u8]| {
    let Some((&which, rest)) = data.split_first() else {
        return;
    };
    let text = String::from_utf8_lossy(rest);
    match which % 6 {
        0 => {
            if let Ok(c) = from_text::<praxis_learn::ppo::PpoConfig>(&text, "fuzz") {
                let _ = c.check();
            }
        }
        1 => {
            if let Ok(c) = from_text::<praxis_learn::blackbox::BlackboxConfig>(&text, "fuzz") {
                let _ = c.check();
            }
        }
        2 => {
            let _ = from_text::<praxis_learn::ik::supervised::SupervisedConfig>(&text, "fuzz");
        }
        3 => {
            let _ = from_text::<praxis_learn::pitch::PitchConfig>(&text, "fuzz");
        }
        4 => {
            let items: Vec<&str> = text.split_whitespace().collect();
            if let Ok(pairs) = praxis_env::parse_pairs(&items) {
                let settings = praxis_env::text_settings(&pairs);
                let _ = praxis_env::read_config::<praxis_env::tasks::PandaConfig>(
                    "PandaTargetEnv-v0",
                    &settings,
                );
            }
        }
        _ => {
            let items: Vec<&str> = text.split_whitespace().collect();
            if let Ok(pairs) = praxis_env::parse_pairs(&items) {
                let settings = praxis_env::text_settings(&pairs);
                let _ = praxis_env::read_config::<praxis_env::tasks::PandaReachConfig>(
                    "PandaReach-v0",
                    &settings,
                );
            }
        }
    }
});
