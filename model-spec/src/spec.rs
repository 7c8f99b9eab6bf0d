//! Convenience methods on the resolved [`Spec`].

use crate::ast::{ParamValue, Spec};
use crate::eval::eval;

impl Spec {
    /// The default value of every parameter, in the order of [`Spec::params`]; derived
    /// parameters are evaluated (each follows the ones it uses).
    pub fn param_values(&self) -> Vec<f64> {
        let mut values = Vec::with_capacity(self.params.len());
        for p in &self.params {
            let v = match &p.value {
                ParamValue::Value(v) => *v,
                ParamValue::Derived(e) => eval(&e.node, &values),
            };
            values.push(v);
        }
        values
    }

    /// Index of the parameter of that name.
    pub fn param_index(&self, name: &str) -> Option<usize> {
        self.params.iter().position(|p| p.name == name)
    }

    /// Index of the body of that name.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Index of the point of that name.
    pub fn point_index(&self, name: &str) -> Option<usize> {
        self.points.iter().position(|p| p.name == name)
    }

    /// Index of the joint of that name.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Index of the road channel of that name.
    pub fn road_index(&self, name: &str) -> Option<usize> {
        self.roads.iter().position(|r| r.name == name)
    }

    /// Index of the element of that name.
    pub fn element_index(&self, name: &str) -> Option<usize> {
        self.elements.iter().position(|e| e.name == name)
    }

    /// Index of the output of that name.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|o| o.name == name)
    }
}
