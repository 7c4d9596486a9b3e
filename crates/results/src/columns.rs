//! The types of the contract's column tables ([`crate::poses`], [`crate::summary`]).

/// The Arrow type of a result column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnType {
    /// UTF-8 text.
    Text,
    /// 64-bit float.
    Float64,
    /// Unsigned 64-bit count.
    UInt64,
    /// Unsigned 32-bit count.
    UInt32,
    /// Boolean.
    Boolean,
}

impl ColumnType {
    /// The name the README and the Parquet schema use.
    pub fn name(self) -> &'static str {
        match self {
            ColumnType::Text => "String",
            ColumnType::Float64 => "Float64",
            ColumnType::UInt64 => "UInt64",
            ColumnType::UInt32 => "UInt32",
            ColumnType::Boolean => "Boolean",
        }
    }
}

/// One fixed column of a result file as the contract defines it: the writer builds its
/// schema from these, the reader checks a file against them, and the README's list is held to
/// them by a test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColumnSpec {
    /// Column name.
    pub name: &'static str,
    /// Its type.
    pub kind: ColumnType,
    /// Whether a row may hold null.
    pub nullable: bool,
    /// Whether files written before the column existed may lack it (it then reads as null, or
    /// as NaN for a column that is never null).
    pub added_later: bool,
    /// Unit, empty when it has none.
    pub unit: &'static str,
}

pub(crate) const fn column(
    name: &'static str,
    kind: ColumnType,
    nullable: bool,
    unit: &'static str,
) -> ColumnSpec {
    ColumnSpec {
        name,
        kind,
        nullable,
        added_later: false,
        unit,
    }
}

pub(crate) const fn later(spec: ColumnSpec) -> ColumnSpec {
    ColumnSpec {
        added_later: true,
        ..spec
    }
}
