//! The engine's output as plain data: a table of named entries — columns (one value per row),
//! matrices (the per-minute curves, the trace frames), nested tables and scalars. Each model's
//! `metrics` (and `trace`) owns its schema; a binding converts any table without knowing it.

/// One column of values.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    F64(Vec<f64>),
    F32(Vec<f32>),
    U8(Vec<u8>),
    U32(Vec<u32>),
    U64(Vec<u64>),
    I64(Vec<i64>),
    Bool(Vec<bool>),
}

/// A row-major matrix: `rows` x `cols` values.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix {
    pub rows: usize,
    pub cols: usize,
    pub data: Column,
}

/// One named entry of a table.
#[derive(Debug, Clone, PartialEq)]
pub enum Entry {
    Column(Column),
    Matrix(Matrix),
    Table(Table),
    Int(i64),
    Float(f64),
    /// A short list of names (target kinds, mode names).
    Names(Vec<String>),
    /// A short list of numbers (zone bounds).
    Floats(Vec<f64>),
    /// A fixed group of numbers (a point and its radius).
    Tuple(Vec<f64>),
}

/// Named entries, in order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    pub entries: Vec<(&'static str, Entry)>,
}

impl Table {
    pub fn new() -> Table {
        Table::default()
    }

    /// This table with `entry` appended as `name`.
    pub fn with(mut self, name: &'static str, entry: impl Into<Entry>) -> Table {
        self.entries.push((name, entry.into()));
        self
    }
}

impl Matrix {
    /// The rows, each `cols` long, laid end to end.
    pub fn from_rows<T: Copy>(rows: usize, cols: usize, data: Vec<T>) -> Matrix
    where
        Column: From<Vec<T>>,
    {
        Matrix { rows, cols, data: Column::from(data) }
    }
}

macro_rules! column_from {
    ($($t:ty => $v:ident),*) => {$(
        impl From<Vec<$t>> for Column {
            fn from(v: Vec<$t>) -> Column {
                Column::$v(v)
            }
        }
        impl From<Vec<$t>> for Entry {
            fn from(v: Vec<$t>) -> Entry {
                Entry::Column(Column::$v(v))
            }
        }
    )*};
}
column_from!(f64 => F64, f32 => F32, u8 => U8, u32 => U32, u64 => U64, i64 => I64, bool => Bool);

impl From<Matrix> for Entry {
    fn from(m: Matrix) -> Entry {
        Entry::Matrix(m)
    }
}

impl From<Table> for Entry {
    fn from(t: Table) -> Entry {
        Entry::Table(t)
    }
}
