use super::{ForceProvider, StageForces};
use crate::{
    dynamics::{aba, aba_from_joint_placements, RootMotion},
    kinematics::forward_kinematics,
    spatial::Force,
    Data, Model, Result, MAX_NV,
};

/// `v̇` at one stage: the control, the environment forces at `t` (those the control left in
/// `forces` when it returns `true`, else evaluated here), then the ABA.
#[allow(clippy::too_many_arguments)]
pub(crate) fn stage_acceleration<'d, C>(
    model: &Model,
    data: &'d mut Data,
    environment: Option<&dyn ForceProvider>,
    t: f64,
    q: &[f64],
    v: &[f64],
    control: &mut C,
    forces: &mut StageForces,
) -> Result<&'d [f64]>
where
    C: FnMut(f64, &[f64], &[f64], &mut [f64], &mut StageForces) -> Result<bool>,
{
    let mut tau = [0.0; MAX_NV];
    let shared = control(t, q, v, &mut tau[..model.nv()], forces)?;
    match environment {
        None => aba(model, data, q, v, &tau[..model.nv()], &RootMotion::INERTIAL, None),
        Some(env) => {
            if !shared {
                forward_kinematics(model, data, q)?;
                // Only the model's bodies: the ABA ignores the entries past them.
                forces.fext.forces.iter_mut().take(model.n_bodies()).for_each(|f| *f = Force::zero());
                forces.root = env.forces(model, data, t, v, &mut forces.fext)?;
                // The forward kinematics pass above placed the joints at `q`.
                return aba_from_joint_placements(model, data, v, &tau[..model.nv()], &forces.root, Some(&forces.fext));
            }
            aba(model, data, q, v, &tau[..model.nv()], &forces.root, Some(&forces.fext))
        }
    }
}
