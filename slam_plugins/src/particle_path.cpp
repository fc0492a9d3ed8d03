#include "slam_plugins/particle_path.h"

#include <unordered_set>

namespace slam_plugins {

using wheelchair_hw::Pose2D;

ParticlePath::Node::~Node() {
  // Unlink the ancestors this node was the last holder of one by one, so that
  // dropping a path of a million poses does not recurse a million deep.
  std::shared_ptr<Node> p = std::move(parent);
  while (p && p.use_count() == 1) {
    std::shared_ptr<Node> up = std::move(p->parent);
    p.reset();  // its parent is empty now: no recursion
    p = std::move(up);
  }
}

void ParticlePath::push(const Pose2D& pose) {
  const std::size_t depth = head_ ? head_->depth + 1 : 0;
  head_ = std::make_shared<Node>(pose, depth, std::move(head_));
}

std::vector<Pose2D> ParticlePath::poses() const {
  std::vector<Pose2D> out(size());
  for (const Node* n = head_.get(); n; n = n->parent.get()) out[n->depth] = n->pose;
  return out;
}

std::size_t ParticlePath::commonLength(const ParticlePath& other) const {
  const Node* a = head_.get();
  const Node* b = other.head_.get();
  while (a && b && a != b) {
    if (a->depth >= b->depth) {
      a = a->parent.get();
    } else {
      b = b->parent.get();
    }
  }
  return a && a == b ? a->depth + 1 : 0;
}

std::size_t ParticlePath::countNodes(const std::vector<const ParticlePath*>& paths) {
  std::unordered_set<const Node*> seen;
  for (const ParticlePath* p : paths) {
    for (const Node* n = p->head_.get(); n; n = n->parent.get()) {
      if (!seen.insert(n).second) break;  // the rest of this branch is counted already
    }
  }
  return seen.size();
}

}  // namespace slam_plugins
