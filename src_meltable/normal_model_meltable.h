/* meltable: registers the model word `meltable` in LIGGGHTS's granular
 * contact-model factory, so decks write `pair_style gran model meltable
 * tangential history`.  The real pair loop is PairStyles::GranularMeltable
 * (pair_gran_meltable.h), registered for exactly that combination.
 *
 * The id 40 is high enough that LIGGGHTS's Make.sh generates no stock
 * GRAN_MODEL combination with it.  The NormalModel<MELTABLE> below is only
 * reached through LIGGGHTS's generic fallback, i.e. for a combination the
 * package does not provide (a wall, or other tangential/cohesion/rolling
 * words): it stops with an error naming what is allowed. */
#ifdef NORMAL_MODEL
NORMAL_MODEL(MELTABLE,meltable,40)
#else
#ifndef NORMAL_MODEL_MELTABLE_H_
#define NORMAL_MODEL_MELTABLE_H_

#include "contact_models.h"
#include "normal_model_base.h"
#include "error.h"

namespace LIGGGHTS {
namespace ContactModels {

  template<>
  class NormalModel<MELTABLE> : public NormalModelBase
  {
  public:
    NormalModel(LAMMPS * lmp, IContactHistorySetup * hsetup, class ContactModelBase * c) :
      NormalModelBase(lmp, hsetup, c)
    {
      if (c && c->is_wall())
        error->all(FLERR, "fix wall/gran: model 'meltable' is not available for walls "
                          "(allowed with pair_style gran only; use model hertz for the wall)");
      error->all(FLERR, "pair_style gran model meltable: needs 'tangential history' and no "
                        "cohesion, rolling_friction or surface keyword "
                        "(allowed: pair_style gran model meltable tangential history [keywords])");
    }
    void beginPass(SurfacesIntersectData&, ForceData&, ForceData&) {}
    void endPass(SurfacesIntersectData&, ForceData&, ForceData&) {}
    void connectToProperties(PropertyRegistry&) {}
    void registerSettings(Settings&) {}
    void surfacesIntersect(SurfacesIntersectData&, ForceData&, ForceData&) {}
    void surfacesClose(SurfacesCloseData&, ForceData&, ForceData&) {}
    inline void postSettings(IContactHistorySetup *, ContactModelBase *) {}
    inline double stressStrainExponent() { return 1.5; }
  };

}
}

#endif
#endif
