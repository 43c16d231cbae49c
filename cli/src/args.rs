//! A small `--flag value` parser: repeated flags keep every value; unknown flags are errors.

pub struct Args {
    command: String,
    values: Vec<(String, String)>,
    known: &'static [&'static str],
    switches: Vec<String>,
}

/// Flags beyond `--flag value`: `switches` take no value (`--refine`); `multi` flags take every
/// following word up to the next `--flag` (`--demos1 a.csv b.csv`, so a shell glob works).
pub struct Extra {
    pub switches: &'static [&'static str],
    pub multi: &'static [&'static str],
}

impl Args {
    /// `known`: the flags this command accepts (without `--`).
    pub fn parse(command: &str, args: &[&str], known: &'static [&'static str]) -> Result<Args, String> {
        Self::parse_extra(command, args, known, &Extra { switches: &[], multi: &[] })
    }

    /// [`Args::parse`] with value-less switches and multi-valued flags (both also listed in `known`).
    pub fn parse_extra(
        command: &str,
        args: &[&str],
        known: &'static [&'static str],
        extra: &Extra,
    ) -> Result<Args, String> {
        let mut values = Vec::new();
        let mut switches = Vec::new();
        let mut it = args.iter().peekable();
        while let Some(a) = it.next() {
            let flag = a.strip_prefix("--").ok_or_else(|| format!("{command}: expected a --flag, found '{a}'"))?;
            if !known.contains(&flag) {
                return Err(format!(
                    "{command}: unknown flag --{flag}; accepted: {}",
                    known.iter().map(|k| format!("--{k}")).collect::<Vec<_>>().join(" ")
                ));
            }
            if extra.switches.contains(&flag) {
                switches.push(flag.to_string());
                continue;
            }
            let v = it.next().ok_or_else(|| format!("{command}: --{flag} needs a value"))?;
            values.push((flag.to_string(), v.to_string()));
            if extra.multi.contains(&flag) {
                while let Some(more) = it.next_if(|w| !w.starts_with("--")) {
                    values.push((flag.to_string(), more.to_string()));
                }
            }
        }
        Ok(Args { command: command.to_string(), values, known, switches })
    }

    /// Whether the value-less switch `--flag` was given.
    pub fn switch(&self, flag: &str) -> bool {
        debug_assert!(self.known.contains(&flag));
        self.switches.iter().any(|s| s == flag)
    }

    pub fn all(&self, flag: &str) -> Vec<&str> {
        debug_assert!(self.known.contains(&flag));
        self.values.iter().filter(|(f, _)| f == flag).map(|(_, v)| v.as_str()).collect()
    }

    pub fn get(&self, flag: &str) -> Result<Option<&str>, String> {
        match self.all(flag).as_slice() {
            [] => Ok(None),
            [v] => Ok(Some(v)),
            _ => Err(format!("{}: --{flag} given more than once", self.command)),
        }
    }

    pub fn required(&self, flag: &str) -> Result<&str, String> {
        self.get(flag)?.ok_or_else(|| format!("{}: --{flag} is required", self.command))
    }

    pub fn number(&self, flag: &str) -> Result<Option<f64>, String> {
        self.get(flag)?
            .map(|v| v.parse::<f64>().map_err(|_| format!("{}: --{flag} {v}: expected a number", self.command)))
            .transpose()
    }

    /// A comma-separated list of numbers (e.g. `--goal 0.4,0.1,0.3`).
    pub fn numbers(&self, flag: &str) -> Result<Option<Vec<f64>>, String> {
        self.get(flag)?
            .map(|v| {
                v.split(',')
                    .map(|x| {
                        x.trim()
                            .parse::<f64>()
                            .map_err(|_| format!("{}: --{flag} {v}: '{x}' is not a number", self.command))
                    })
                    .collect()
            })
            .transpose()
    }
}
