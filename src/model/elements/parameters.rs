//! An element's parameters as a vehicle file gives them (the keys of its `[[element]]` table
//! other than `name`, `type`, `from`, `to` and `x_m`), read and validated by its type's module.
//! Every error names the field (`element[2].inertance_kg`, or the variant's entry) and the rule;
//! a key the type does not take is refused, listing the ones it does.

use crate::error::Result;
use crate::model::params::check::Check;

/// The parameter table of one element, with the field prefix that names it in errors.
#[derive(Debug)]
pub struct Parameters<'a> {
    table: &'a toml::Table,
    prefix: &'a str,
    check: &'a Check<'a>,
    used: Vec<&'static str>,
}

impl<'a> Parameters<'a> {
    /// The parameters `table` of the element named `prefix` in errors (e.g. `element[2]`).
    pub(crate) fn new(table: &'a toml::Table, prefix: &'a str, check: &'a Check<'a>) -> Self {
        Parameters {
            table,
            prefix,
            check,
            used: Vec::new(),
        }
    }

    /// The field path of `key`.
    pub fn field(&self, key: &str) -> String {
        format!("{}.{key}", self.prefix)
    }

    fn number(&mut self, key: &'static str) -> Result<Option<f64>> {
        self.used.push(key);
        match self.table.get(key) {
            None => Ok(None),
            Some(toml::Value::Float(v)) => Ok(Some(*v)),
            Some(toml::Value::Integer(v)) => Ok(Some(*v as f64)),
            Some(other) => Err(self
                .check
                .err(&self.field(key), other, "must be a number")
                .into()),
        }
    }

    /// A required parameter `> 0`.
    pub fn positive(&mut self, key: &'static str) -> Result<f64> {
        self.required(key, Check::positive)
    }

    /// A required parameter `>= 0`.
    pub fn non_negative(&mut self, key: &'static str) -> Result<f64> {
        self.required(key, Check::non_negative)
    }

    /// A required parameter, checked by `rule`; missing is an error naming the field.
    fn required(
        &mut self,
        key: &'static str,
        rule: fn(&Check<'a>, &str, f64) -> Result<f64>,
    ) -> Result<f64> {
        match self.number(key)? {
            Some(v) => rule(self.check, &self.field(key), v),
            None => Err(self
                .check
                .err(
                    &self.field(key),
                    "missing",
                    "a required parameter of this type",
                )
                .into()),
        }
    }

    /// An optional parameter `>= 0`, `None` when absent.
    pub fn optional_non_negative(&mut self, key: &'static str) -> Result<Option<f64>> {
        match self.number(key)? {
            Some(v) => self.check.non_negative(&self.field(key), v).map(Some),
            None => Ok(None),
        }
    }

    /// An optional parameter `>= 0`, `default` when absent.
    pub fn non_negative_or(&mut self, key: &'static str, default: f64) -> Result<f64> {
        match self.number(key)? {
            Some(v) => self.check.non_negative(&self.field(key), v),
            None => Ok(default),
        }
    }

    /// An invalid-input error on `key` with `value` and `rule`.
    pub fn error(&self, key: &str, value: impl std::fmt::Display, rule: &str) -> crate::Error {
        self.check.err(&self.field(key), value, rule).into()
    }

    /// Refuses the keys no accessor asked for (call after reading every parameter).
    pub fn finish(&self, type_name: &str) -> Result<()> {
        if let Some(key) = self.table.keys().find(|k| !self.used.contains(&k.as_str())) {
            return Err(self.error(
                key,
                "unknown parameter",
                &format!(
                    "not a parameter of type `{type_name}` (it takes: {})",
                    self.used.join(", ")
                ),
            ));
        }
        Ok(())
    }
}
